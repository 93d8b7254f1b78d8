// Reading a fuzz input as a sequence of typed values. Short inputs are padded
// with zero bytes, so every input of any length maps to one value sequence.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

namespace kairos::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  /// The next sizeof(T) bytes as a T, bit for bit (any pattern: NaN, huge, negative counts).
  template <class T>
  T raw() {
    static_assert(std::is_trivially_copyable<T>::value, "raw() copies bytes");
    T v;
    std::memset(static_cast<void*>(&v), 0, sizeof v);
    const std::size_t k = n_ < sizeof v ? n_ : sizeof v;
    if (k) std::memcpy(static_cast<void*>(&v), p_, k);
    p_ += k;
    n_ -= k;
    return v;
  }
  std::uint8_t byte() { return raw<std::uint8_t>(); }
  bool flag() { return (byte() & 1) != 0; }

  /// A double that is raw bits one time in eight, a special value one time in
  /// eight, and otherwise a moderate number (|x| up to about 1e4) so that the
  /// ordinary branches of the code under test are reached too.
  double real() {
    const std::uint8_t tag = byte();
    switch (tag & 7) {
      case 0:
        return raw<double>();
      case 1: {
        constexpr double kSpecial[] = {0.0,
                                       -0.0,
                                       std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::lowest(),
                                       std::numeric_limits<double>::denorm_min(),
                                       std::numeric_limits<double>::epsilon(),
                                       1e300,
                                       -1e300,
                                       1e-300};
        return kSpecial[(tag >> 3) % (sizeof kSpecial / sizeof kSpecial[0])];
      }
      default: {
        const double scale[] = {1.0 / 256.0, 1.0 / 16.0, 1.0, 16.0};
        return static_cast<double>(raw<std::int16_t>()) * scale[(tag >> 3) & 3];
      }
    }
  }

  /// Everything left, as text.
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(p_), n_);
    p_ += n_;
    n_ = 0;
    return s;
  }
  std::size_t left() const { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

/// A violated property: print it and abort, which libFuzzer and the driver
/// both report as a crash with the input saved.
[[noreturn]] inline void fail(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: property violated: %s\n", target, what.c_str());
  std::abort();
}

}  // namespace kairos::fuzz
