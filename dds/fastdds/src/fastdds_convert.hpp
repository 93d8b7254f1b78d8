// Plain kairos::dds::msg structs <-> fastddsgen-generated kairos::msg types.
// Private to the Fast DDS backend: the generated header never leaves it.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <mutex>
#include <type_traits>
#include <utility>

#include "kairos/dds/dds.hpp"
#include "kairos/dds/messages.hpp"
#include "kairosPubSubTypes.h"  // fastddsgen output, in this backend's own binary dir

namespace kairos::dds::fastdds {

namespace gen = ::kairos::msg;
namespace plain = ::kairos::dds::msg;

// The generated TopicDataType::getKey() writes into a per-type scratch buffer
// (m_keyBuffer / m_md5), so it is not reentrant. It is called by write() on user
// threads and by the receive threads of the readers of the same participant:
// serialise it.
template <class PubSub>
class LockedPubSubType : public PubSub {
 public:
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    std::lock_guard<std::mutex> lock(key_mutex_);
    return PubSub::getKey(data, handle, force_md5);
  }

 private:
  std::mutex key_mutex_;
};

// Conversions built from the IDL's field lists: every field is copied by name
// through the generated accessor g.<field>(), and its type is checked against
// fastddsgen's at compile time, so a field fastddsgen generates differently
// (or not at all) fails the build instead of being dropped.

// The fastddsgen class of each plain message, gen::<IDL name>, and its PubSubType.
template <class Plain> struct GenType;
#define KAIROS_FD_GENTYPE(S) \
  template <> struct GenType<plain::S> { using type = gen::S; using pubsub = gen::S##PubSubType; };
KAIROS_MSG_TYPES(KAIROS_FD_GENTYPE)
#undef KAIROS_FD_GENTYPE

// Whether plain member type P is represented by generated member type G: the
// same arithmetic type, std::array element-wise, a message as its class.
template <class P, class G> struct SameShape : std::is_same<P, G> {};
template <class T, class U, std::size_t N> struct SameShape<std::array<T, N>, std::array<U, N>> : SameShape<T, U> {};
#define KAIROS_FD_SHAPE(S) \
  template <> struct SameShape<plain::S, gen::S> : std::true_type {};
KAIROS_MSG_TYPES(KAIROS_FD_SHAPE)
#undef KAIROS_FD_SHAPE

#define KAIROS_FD_CHECK(S, f)                                                                              \
  static_assert(SameShape<decltype(plain::S::f), std::remove_reference_t<decltype(std::declval<gen::S&>().f())>>::value, \
                "fastdds: field " #S "." #f " of fastddsgen's kairos::msg::" #S " differs from the IDL field list");
#define KAIROS_FD_CHECK_STRUCT(S) KAIROS_MSG_FIELDS_##S(KAIROS_FD_CHECK)
KAIROS_MSG_TYPES(KAIROS_FD_CHECK_STRUCT)
#undef KAIROS_FD_CHECK_STRUCT
#undef KAIROS_FD_CHECK

// Declared first so that arrays of nested messages find them.
#define KAIROS_FD_DECLARE(S)                                 \
  inline void to_gen(const plain::S& s, gen::S& g);          \
  inline void from_gen(const gen::S& g, plain::S& s);
KAIROS_MSG_TYPES(KAIROS_FD_DECLARE)
#undef KAIROS_FD_DECLARE

template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0> void to_gen(const T& s, T& g) { g = s; }
template <class T, std::enable_if_t<std::is_arithmetic_v<T>, int> = 0> void from_gen(const T& g, T& s) { s = g; }
template <class T, class U, std::size_t N> void to_gen(const std::array<T, N>& s, std::array<U, N>& g) {
  for (std::size_t i = 0; i < N; ++i) to_gen(s[i], g[i]);
}
template <class T, class U, std::size_t N> void from_gen(const std::array<U, N>& g, std::array<T, N>& s) {
  for (std::size_t i = 0; i < N; ++i) from_gen(g[i], s[i]);
}

#define KAIROS_FD_TO(S, f) to_gen(s.f, g.f());
#define KAIROS_FD_FROM(S, f) from_gen(g.f(), s.f);
#define KAIROS_FD_DEFINE(S)                                                                     \
  inline void to_gen(const plain::S& s, gen::S& g) { KAIROS_MSG_FIELDS_##S(KAIROS_FD_TO) }      \
  inline void from_gen(const gen::S& g, plain::S& s) { KAIROS_MSG_FIELDS_##S(KAIROS_FD_FROM) }
KAIROS_MSG_TYPES(KAIROS_FD_DEFINE)
#undef KAIROS_FD_DEFINE
#undef KAIROS_FD_FROM
#undef KAIROS_FD_TO

// Per topic type: the generated class, its PubSubType and the conversions.
template <class Plain> struct Convert {
  using Gen = typename GenType<Plain>::type;
  using PubSub = typename GenType<Plain>::pubsub;
  static constexpr TopicType type = TopicTraits<Plain>::type;
  static void to_gen(const Plain& s, Gen& g) { fastdds::to_gen(s, g); }
  static void from_gen(const Gen& g, Plain& s) { fastdds::from_gen(g, s); }
};
}  // namespace kairos::dds::fastdds
