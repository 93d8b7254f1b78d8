// One vendor's conversions (plain kairos::dds::msg <-> generated type), built
// from the IDL field lists: every field of every message, with all-distinct
// values (the test pattern), arrives in the vendor type under its own name and
// comes back equal. Compiled once per vendor (KAIROS_TEST_CYCLONE or
// KAIROS_TEST_FASTDDS): both vendors' headers are called kairos.h.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>

#include "kairos/dds/messages.hpp"
#include "kairos/dds/pattern.hpp"

#if defined(KAIROS_TEST_CYCLONE)
#include "cyclone_convert.hpp"
namespace vendor = kairos::dds::cyclone;
template <class P> using VendorType = typename vendor::CType<P>::type;
template <class P> void to_vendor(const P& p, VendorType<P>& v) { vendor::to_c(p, v); }
template <class P> void from_vendor(const VendorType<P>& v, P& p) { vendor::from_c(v, p); }
#define KAIROS_VENDOR_MEMBER(v, f) (v).f
#elif defined(KAIROS_TEST_FASTDDS)
#include "fastdds_convert.hpp"
namespace vendor = kairos::dds::fastdds;
template <class P> using VendorType = typename vendor::GenType<P>::type;
template <class P> void to_vendor(const P& p, VendorType<P>& v) { vendor::to_gen(p, v); }
template <class P> void from_vendor(const VendorType<P>& v, P& p) { vendor::from_gen(v, p); }
#define KAIROS_VENDOR_MEMBER(v, f) (v).f()
#else
#error "define KAIROS_TEST_CYCLONE or KAIROS_TEST_FASTDDS"
#endif

namespace msg = kairos::dds::msg;
namespace pattern = kairos::dds::pattern;

namespace {

// Path of the first leaf where the plain value differs from the vendor's
// member of the same name ("" when all agree). Vendor members are read by
// name, independently of the conversion under test.
template <class P, class V> std::string differs(const P& p, const V& v, const std::string& path);

template <class T, std::size_t N, class V> std::string differs_array(const std::array<T, N>& p, const V& v,
                                                                     const std::string& path) {
  for (std::size_t i = 0; i < N; ++i)
    if (auto d = differs(p[i], v[i], path + "[" + std::to_string(i) + "]"); !d.empty()) return d;
  return {};
}

#define KAIROS_T_FIELD(S, f) \
  if (auto d = differs(p.f, KAIROS_VENDOR_MEMBER(v, f), path + "." #f); !d.empty()) return d;
#define KAIROS_T_STRUCT(S)                                                                    \
  std::string differs_struct(const msg::S& p, const VendorType<msg::S>& v, const std::string& path) { \
    KAIROS_MSG_FIELDS_##S(KAIROS_T_FIELD) return {};                                          \
  }
KAIROS_MSG_TYPES(KAIROS_T_STRUCT)
#undef KAIROS_T_STRUCT
#undef KAIROS_T_FIELD

template <class T> struct IsStdArray : std::false_type {};
template <class T, std::size_t N> struct IsStdArray<std::array<T, N>> : std::true_type {};

template <class P, class V> std::string differs(const P& p, const V& v, const std::string& path) {
  if constexpr (msg::kIsMessage<P>) {
    return differs_struct(p, v, path);
  } else if constexpr (IsStdArray<P>::value) {
    return differs_array(p, v, path);
  } else {
    static_assert(std::is_same_v<P, std::remove_cv_t<std::remove_reference_t<V>>>, "vendor type differs");
    return p == v ? std::string() : path;
  }
}

template <class P> void expect_round_trip(const P& p, const char* what) {
  VendorType<P> v{};
  to_vendor(p, v);
  EXPECT_EQ(differs(p, v, what), "") << "the vendor type holds a different value in this field";
  P back;
  from_vendor(v, back);
  EXPECT_TRUE(back == p) << what << " changed in a round trip";
  // The default-constructed plain value must not survive: from_vendor wrote every field.
  EXPECT_FALSE(back == P{}) << what;
}

}  // namespace

// Types with a test pattern (pattern::fill): every topic type.
template <class T, class = void> struct HasPattern : std::false_type {};
template <class T>
struct HasPattern<T, std::void_t<decltype(pattern::fill(std::declval<T&>(), 0, 1))>> : std::true_type {};

// Round trip of pattern sample i if T is a topic type; returns whether it was.
template <class T> bool round_trip_topic_type(std::uint64_t i, const char* name) {
  if constexpr (HasPattern<T>::value) {
    expect_round_trip(pattern::make<T>(i, 3), name);
    return true;
  } else {
    return false;
  }
}

TEST(WireBackend, EveryFieldOfEveryTopicTypeRoundTrips) {
  // Every type of the IDL (KAIROS_MSG_TYPES): a new topic type is covered
  // once it has its pattern; only the nested types have none (next test).
  std::set<std::string> without_pattern;
  for (std::uint64_t i : {0ull, 1ull, 7ull, 1234567ull}) {
#define KAIROS_T_ROUND_TRIP(S) \
  if (!round_trip_topic_type<msg::S>(i, #S)) without_pattern.insert(#S);
    KAIROS_MSG_TYPES(KAIROS_T_ROUND_TRIP)
#undef KAIROS_T_ROUND_TRIP
  }
  EXPECT_EQ(without_pattern, (std::set<std::string>{"PlanPhase", "SwarmVehicle"}));
}

TEST(WireBackend, NestedTypesRoundTrip) {
  const auto plan = pattern::make<msg::Plan>(5);
  for (const auto& ph : plan.phases) expect_round_trip(ph, "PlanPhase");
  const auto swarm = pattern::make<msg::SwarmState>(5);
  for (const auto& v : swarm.vehicles) expect_round_trip(v, "SwarmVehicle");
}

// The checker itself can fail: a vendor value changed after the conversion is found by name.
TEST(WireBackend, CheckerNamesAChangedVendorField) {
  const auto p = pattern::make<msg::Plan>(2);
  VendorType<msg::Plan> v{};
  to_vendor(p, v);
  KAIROS_VENDOR_MEMBER(KAIROS_VENDOR_MEMBER(v, phases)[3], radius_rate_mps) += 1.0;
  EXPECT_EQ(differs(p, v, "Plan"), "Plan.phases[3].radius_rate_mps");
}
