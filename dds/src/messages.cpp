#include "kairos/dds/messages.hpp"

namespace kairos::dds::msg {
namespace {

// Every field of the IDL, through the visitor: a new field is compared without
// an edit here. Nested messages and std::array use their own ==.
template <class S> bool fields_equal(const S& a, const S& b) {
  bool eq = true;
  for_each_field(a, [&](auto field, const auto& x) { eq = eq && x == b.*decltype(field)::member; });
  return eq;
}

}  // namespace

#define KAIROS_MSG_EQUAL(S) \
  bool operator==(const S& a, const S& b) { return fields_equal(a, b); }
KAIROS_MSG_TYPES(KAIROS_MSG_EQUAL)
#undef KAIROS_MSG_EQUAL

}  // namespace kairos::dds::msg
