// Every kairos message type as XCDR1, driven by the field lists generated from
// idl/kairos.idl (dds::msg::for_each_field): fields in IDL order, nested
// structs and arrays element by element, so a new IDL field is serialized
// without a line here.
#include "kairos/mcap/kairos_cdr.hpp"

#include <array>
#include <type_traits>

#include "kairos/mcap/cdr.hpp"

namespace kairos::mcap {
namespace {

template <class T> struct IsStdArray : std::false_type {};
template <class T, std::size_t N> struct IsStdArray<std::array<T, N>> : std::true_type {};

template <class T>
void put_value(CdrWriter& w, const T& v) {
  if constexpr (dds::msg::kIsMessage<T>) {
    for_each_field(v, [&w](auto, const auto& field) { put_value(w, field); });
  } else if constexpr (IsStdArray<T>::value) {
    for (const auto& e : v) put_value(w, e);
  } else {
    static_assert(std::is_arithmetic_v<T>, "an IDL field type the CDR writer does not know");
    w.put(v);
  }
}

template <class M>
void serialize(const M& m, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  put_value(w, m);
}

}  // namespace

void to_cdr(const dds::msg::VehicleState& m, std::vector<std::uint8_t>& out) { serialize(m, out); }
void to_cdr(const dds::msg::Command& m, std::vector<std::uint8_t>& out) { serialize(m, out); }
void to_cdr(const dds::msg::Plan& m, std::vector<std::uint8_t>& out) { serialize(m, out); }
void to_cdr(const dds::msg::SwarmState& m, std::vector<std::uint8_t>& out) { serialize(m, out); }
void to_cdr(const dds::msg::AgentStatus& m, std::vector<std::uint8_t>& out) { serialize(m, out); }
void to_cdr(const dds::msg::TargetFix& m, std::vector<std::uint8_t>& out) { serialize(m, out); }

}  // namespace kairos::mcap
