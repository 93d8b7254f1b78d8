// Plain C++ mirrors of the wire types in idl/kairos.idl (module kairos::msg).
// Units and frames are documented in the IDL; the field names are the same.
// Generated vendor types never leave a backend: nodes use only these structs.
//
// The members themselves come from the IDL (KAIROS_MSG_MEMBERS_<S>, generated
// at build time into kairos/dds/msg_fields.hpp): a field is added or changed in
// the IDL only. What is written here is C++ convenience around the fields
// (constants, the AgentStatus phase enum and note helpers) and the field
// visitor for_each_field that equality, the test patterns, the backends'
// conversions and kairos_wire are built on.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

#include "kairos/dds/msg_fields.hpp"

namespace kairos::dds::msg {

struct VehicleState {
  KAIROS_MSG_MEMBERS_VehicleState
};

struct Command {
  KAIROS_MSG_MEMBERS_Command
};

// IDL name: kairos::msg::PlanPhase (see the IDL for why).
struct Phase {
  KAIROS_MSG_MEMBERS_PlanPhase
};
using PlanPhase = Phase;

struct Plan {
  KAIROS_MSG_MEMBERS_Plan
  static constexpr std::size_t kMaxPhases = std::tuple_size<decltype(phases)>::value;
};

struct SwarmVehicle {
  KAIROS_MSG_MEMBERS_SwarmVehicle
};

struct SwarmState {
  KAIROS_MSG_MEMBERS_SwarmState
  static constexpr std::size_t kChunk = std::tuple_size<decltype(vehicles)>::value;  // vehicles per chunk
};

struct TargetFix {
  KAIROS_MSG_MEMBERS_TargetFix
};

struct AgentStatus {
  enum Phase : std::uint8_t { kStarting = 0, kWaitingPlan = 1, kFlying = 2, kDone = 3, kError = 4 };
  KAIROS_MSG_MEMBERS_AgentStatus
  static constexpr std::size_t kNoteLen = std::tuple_size<decltype(note)>::value;

  void set_note(std::string_view s) {
    note.fill('\0');
    std::memcpy(note.data(), s.data(), s.size() < kNoteLen - 1 ? s.size() : kNoteLen - 1);
  }
  std::string note_str() const { return std::string(note.data(), ::strnlen(note.data(), kNoteLen)); }
};

// A struct of the IDL without a C++ mirror here fails to compile.
#define KAIROS_MSG_DECLARED(S) static_assert(std::is_class_v<S>, #S " is in the IDL but not in messages.hpp");
KAIROS_MSG_TYPES(KAIROS_MSG_DECLARED)
#undef KAIROS_MSG_DECLARED

// ---- field visitor ---------------------------------------------------------
// Field<&S::f> names one field as a type (so a visitor can overload on it) and
// carries its IDL name. for_each_field(m, visit) calls visit(Field<&S::f>{"f"},
// m.f) for every field of m in IDL order; m may be const.
template <auto Member>
struct Field {
  static constexpr auto member = Member;
  const char* name;
};

template <class T> struct IsMessage : std::false_type {};
template <class T> inline constexpr bool kIsMessage = IsMessage<std::remove_cv_t<T>>::value;
// Number of fields of message S (its top-level members).
template <class S> inline constexpr std::size_t kFieldCount = 0;

#define KAIROS_MSG_VISIT_ONE(S, f) visit(Field<&S::f>{#f}, m.f);
#define KAIROS_MSG_COUNT_ONE(S, f) +1
#define KAIROS_MSG_VISITOR(S)                                                        \
  template <> struct IsMessage<S> : std::true_type {};                               \
  template <> inline constexpr std::size_t kFieldCount<S> = 0 KAIROS_MSG_FIELDS_##S(KAIROS_MSG_COUNT_ONE); \
  template <class Visit> constexpr void for_each_field(S& m, Visit&& visit) { KAIROS_MSG_FIELDS_##S(KAIROS_MSG_VISIT_ONE) } \
  template <class Visit> constexpr void for_each_field(const S& m, Visit&& visit) { KAIROS_MSG_FIELDS_##S(KAIROS_MSG_VISIT_ONE) }
KAIROS_MSG_TYPES(KAIROS_MSG_VISITOR)
#undef KAIROS_MSG_VISITOR
#undef KAIROS_MSG_COUNT_ONE
#undef KAIROS_MSG_VISIT_ONE

// A designated visitor: one handler per field, overloaded on Field<&S::f>.
// for_each_field(m, Designated{handlers...}) does not compile when a field of
// m has no handler (or two), so code that must treat every field (kairos_wire)
// is told about a new one by the compiler. Ignore<&S::a, &S::b>{} is the
// handler for fields deliberately left alone.
template <class... Handlers> struct Designated : Handlers... {
  using Handlers::operator()...;
};
template <class... Handlers> Designated(Handlers...) -> Designated<Handlers...>;

template <auto Member> struct IgnoreOne {
  template <class V> constexpr void operator()(Field<Member>, const V&) const {}
};
template <auto... Members> struct Ignore : IgnoreOne<Members>... {
  using IgnoreOne<Members>::operator()...;
};

// Field-for-field equality (doubles compare with ==), used by tests.
#define KAIROS_MSG_DECLARE_EQUAL(S) bool operator==(const S& a, const S& b);
KAIROS_MSG_TYPES(KAIROS_MSG_DECLARE_EQUAL)
#undef KAIROS_MSG_DECLARE_EQUAL
template <class T> bool operator!=(const T& a, const T& b) { return !(a == b); }

}  // namespace kairos::dds::msg
