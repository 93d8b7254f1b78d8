// Minimal XCDR1 little-endian writer for @final types (plain CDR): the 4-byte
// encapsulation header 00 01 00 00 (CDR_LE), then each primitive aligned to
// its own size (at most 8) counted from the end of that header; arrays are
// their elements in order, with no length prefix; sequences and strings
// (the Foxglove schemas) a uint32 length, then the elements.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>
#include <vector>

namespace kairos::mcap {

class CdrWriter {
 public:
  // Appends to `out` (cleared first) starting with the encapsulation header.
  explicit CdrWriter(std::vector<std::uint8_t>& out) : out_(out) {
    out_.assign(kHeader, 0);
    out_[1] = 0x01;  // CDR_LE; bytes 2..3 are the options, zero
  }

  void align(std::size_t n) {
    while ((out_.size() - kHeader) % n != 0) out_.push_back(0);
  }

  template <class T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>, "CDR primitive");
    align(sizeof(T));
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // host is little-endian (checked below)
    out_.insert(out_.end(), b, b + sizeof(T));
  }

  template <class T, std::size_t N>
  void put(const std::array<T, N>& a) {
    for (const T& v : a) put(v);
  }

  // A sequence's element count (its elements follow, each put on its own).
  void put_length(std::size_t n) { put(static_cast<std::uint32_t>(n)); }
  // An IDL string: uint32 length including the terminating NUL, the bytes, NUL.
  void put_string(std::string_view s) {
    put_length(s.size() + 1);
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }

 private:
  static constexpr std::size_t kHeader = 4;
  std::vector<std::uint8_t>& out_;
};

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "CdrWriter copies host bytes: little-endian hosts only");

}  // namespace kairos::mcap
