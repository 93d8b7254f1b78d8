// Driven by the same generated field lists as kairos_cdr.cpp
// (dds::msg::for_each_field), so reading and writing cannot disagree on the
// field order.
#include "kairos/mcap/kairos_cdr_read.hpp"

#include <array>
#include <cstring>
#include <string>
#include <type_traits>

#include "kairos/mcap/kairos_cdr.hpp"

namespace kairos::mcap {
namespace {

template <class T> struct IsStdArray : std::false_type {};
template <class T, std::size_t N> struct IsStdArray<std::array<T, N>> : std::true_type {};

constexpr std::size_t kHeader = 4;

class CdrReader {
 public:
  CdrReader(const std::uint8_t* p, std::size_t n, std::string_view type) : p_(p), n_(n), type_(type) {
    if (n_ < kHeader || p_[0] != 0x00 || p_[1] != 0x01)
      fail(n_ < kHeader ? "shorter than the CDR encapsulation header" : "not little-endian plain CDR (header 00 01)");
    at_ = kHeader;
  }
  template <class T>
  void get(T& v) {
    static_assert(std::is_arithmetic_v<T>, "CDR primitive");
    while ((at_ - kHeader) % sizeof(T) != 0) ++at_;
    if (at_ > n_ || n_ - at_ < sizeof(T)) fail("too short for its fields");
    if constexpr (std::is_same_v<T, bool>) {
      v = p_[at_] != 0;
    } else {
      std::memcpy(&v, p_ + at_, sizeof(T));  // little-endian host (cdr.hpp)
    }
    at_ += sizeof(T);
  }
  void finish() const {
    if (n_ - at_ > 3) fail(std::to_string(n_ - at_) + " bytes after the last field");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw McapError("a " + std::to_string(n_) + "-byte payload is not the CDR of " + std::string(type_) + ": " + what);
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
  std::string_view type_;
};

template <class T>
void get_value(CdrReader& r, T& v) {
  if constexpr (dds::msg::kIsMessage<T>) {
    for_each_field(v, [&r](auto, auto& field) { get_value(r, field); });
  } else if constexpr (IsStdArray<T>::value) {
    for (auto& e : v) get_value(r, e);
  } else {
    static_assert(std::is_arithmetic_v<T>, "an IDL field type the CDR reader does not know");
    r.get(v);
  }
}

template <class M>
void deserialize(const std::uint8_t* data, std::size_t size, M& m) {
  CdrReader r(data, size, kSchemaName<M>);
  m = M{};
  get_value(r, m);
  r.finish();
}

}  // namespace

void from_cdr(const std::uint8_t* d, std::size_t n, dds::msg::VehicleState& m) { deserialize(d, n, m); }
void from_cdr(const std::uint8_t* d, std::size_t n, dds::msg::Command& m) { deserialize(d, n, m); }
void from_cdr(const std::uint8_t* d, std::size_t n, dds::msg::Plan& m) { deserialize(d, n, m); }
void from_cdr(const std::uint8_t* d, std::size_t n, dds::msg::SwarmState& m) { deserialize(d, n, m); }
void from_cdr(const std::uint8_t* d, std::size_t n, dds::msg::AgentStatus& m) { deserialize(d, n, m); }
void from_cdr(const std::uint8_t* d, std::size_t n, dds::msg::TargetFix& m) { deserialize(d, n, m); }

}  // namespace kairos::mcap
