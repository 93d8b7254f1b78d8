// Plain kairos::dds::msg structs <-> idlc-generated C structs (kairos_msg_*).
// Private to the Cyclone backend (and its conversion test). Built from the
// IDL's field lists: every field of every struct is copied by name, and its
// type is checked against idlc's at compile time, so a field idlc generates
// differently (or not at all) fails the build instead of being dropped.
#pragma once

#include <cstddef>
#include <type_traits>

#include "kairos.h"  // idlc output (this backend's binary dir only)
#include "kairos/dds/messages.hpp"

namespace kairos::dds::cyclone {

// The idlc type of each plain message: kairos_msg_<IDL name>.
template <class Plain> struct CType;
#define KAIROS_CY_CTYPE(S) \
  template <> struct CType<msg::S> { using type = kairos_msg_##S; };
KAIROS_MSG_TYPES(KAIROS_CY_CTYPE)
#undef KAIROS_CY_CTYPE

// Whether plain member type P is represented by C member type C: the same
// arithmetic type, std::array<T, N> as T[N], a message as its idlc struct.
template <class P, class C> struct SameShape : std::is_same<P, C> {};
template <class T, std::size_t N, class U> struct SameShape<std::array<T, N>, U[N]> : SameShape<T, U> {};
#define KAIROS_CY_SHAPE(S) \
  template <> struct SameShape<msg::S, kairos_msg_##S> : std::true_type {};
KAIROS_MSG_TYPES(KAIROS_CY_SHAPE)
#undef KAIROS_CY_SHAPE

#define KAIROS_CY_CHECK(S, f)                                                                         \
  static_assert(SameShape<decltype(msg::S::f), decltype(kairos_msg_##S::f)>::value,                   \
                "cyclone: field " #S "." #f " of idlc's kairos_msg_" #S " differs from the IDL field list");
#define KAIROS_CY_CHECK_STRUCT(S)        \
  KAIROS_MSG_FIELDS_##S(KAIROS_CY_CHECK) \
  static_assert(sizeof(msg::S) == sizeof(kairos_msg_##S), \
                "cyclone: kairos_msg_" #S " has members the IDL field list does not name");
KAIROS_MSG_TYPES(KAIROS_CY_CHECK_STRUCT)
#undef KAIROS_CY_CHECK_STRUCT
#undef KAIROS_CY_CHECK

// Declared first so that arrays of nested messages find them.
#define KAIROS_CY_DECLARE(S)                                  \
  inline void to_c(const msg::S& s, kairos_msg_##S& c);       \
  inline void from_c(const kairos_msg_##S& c, msg::S& s);
KAIROS_MSG_TYPES(KAIROS_CY_DECLARE)
#undef KAIROS_CY_DECLARE

template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0> void to_c(const T& s, T& c) { c = s; }
template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0> void from_c(const T& c, T& s) { s = c; }
template <class T, std::size_t N, class U> void to_c(const std::array<T, N>& s, U (&c)[N]) {
  for (std::size_t i = 0; i < N; ++i) to_c(s[i], c[i]);
}
template <class T, std::size_t N, class U> void from_c(const U (&c)[N], std::array<T, N>& s) {
  for (std::size_t i = 0; i < N; ++i) from_c(c[i], s[i]);
}

#define KAIROS_CY_TO(S, f) to_c(s.f, c.f);
#define KAIROS_CY_FROM(S, f) from_c(c.f, s.f);
#define KAIROS_CY_DEFINE(S)                                                                       \
  inline void to_c(const msg::S& s, kairos_msg_##S& c) { KAIROS_MSG_FIELDS_##S(KAIROS_CY_TO) }    \
  inline void from_c(const kairos_msg_##S& c, msg::S& s) { KAIROS_MSG_FIELDS_##S(KAIROS_CY_FROM) }
KAIROS_MSG_TYPES(KAIROS_CY_DEFINE)
#undef KAIROS_CY_DEFINE
#undef KAIROS_CY_FROM
#undef KAIROS_CY_TO

}  // namespace kairos::dds::cyclone
