// kairos_wire: every conversion is exact (bitwise, including signed zeros,
// NaN payload aside) and round trips; plans of every scenario fit the wire.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <functional>
#include <random>
#include <type_traits>
#include <vector>

#include "kairos/dds/pattern.hpp"
#include "kairos/scenario/scenario.hpp"
#include "kairos/wire/wire.hpp"

using namespace kairos;
namespace msg = kairos::dds::msg;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult same_vec(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  for (int i = 0; i < 3; ++i)
    if (!same_bits(a[i], b[i])) return ::testing::AssertionFailure() << "component " << i << ": " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult same_state(const core::VehicleState& a, const core::VehicleState& b) {
  if (auto r = same_vec(a.p_w, b.p_w); !r) return r << " (p_w)";
  if (auto r = same_vec(a.v_w, b.v_w); !r) return r << " (v_w)";
  if (auto r = same_vec(a.omega_b, b.omega_b); !r) return r << " (omega_b)";
  for (int i = 0; i < 4; ++i)
    if (!same_bits(a.q_wb.coeffs()[i], b.q_wb.coeffs()[i])) return ::testing::AssertionFailure() << "q coeff " << i;
  return ::testing::AssertionSuccess();
}

core::VehicleState random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-10.0, 10.0);
  core::VehicleState x;
  x.p_w = Eigen::Vector3d(U(rng), U(rng), U(rng));
  x.v_w = Eigen::Vector3d(U(rng), U(rng), U(rng));
  // Deliberately not normalised: the wire must not touch the numbers.
  x.q_wb = Eigen::Quaterniond(U(rng), U(rng), U(rng), U(rng));
  x.omega_b = Eigen::Vector3d(U(rng), U(rng), U(rng));
  return x;
}

}  // namespace

TEST(Wire, StateRoundTripIsBitExact) {
  std::mt19937_64 rng(42);
  for (int n = 0; n < 1000; ++n) {
    const core::VehicleState x = random_state(rng);
    const msg::VehicleState m = wire::to_msg(7, 123456789ull, 3.25, x, 99);
    EXPECT_EQ(m.id, 7u);
    EXPECT_EQ(m.step, 123456789ull);
    EXPECT_EQ(m.stamp_ns, 99);
    EXPECT_TRUE(same_bits(m.t_s, 3.25));
    ASSERT_TRUE(same_state(wire::from_msg(m), x));
  }
}

TEST(Wire, QuaternionIsScalarFirstOnTheWire) {
  core::VehicleState x;
  x.q_wb = Eigen::Quaterniond(0.1, 0.2, 0.3, 0.4);  // w, x, y, z
  const msg::VehicleState m = wire::to_msg(0, 0, 0.0, x);
  EXPECT_EQ(m.q_wb[0], 0.1);
  EXPECT_EQ(m.q_wb[1], 0.2);
  EXPECT_EQ(m.q_wb[2], 0.3);
  EXPECT_EQ(m.q_wb[3], 0.4);
  const msg::SwarmVehicle v = wire::to_swarm_vehicle(3, true, x);
  EXPECT_EQ(v.q_wb[0], 0.1);
  EXPECT_EQ(v.q_wb[3], 0.4);
}

TEST(Wire, SpecialValuesSurvive) {
  core::VehicleState x;
  x.p_w = Eigen::Vector3d(-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max());
  x.v_w = Eigen::Vector3d(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 1e-300);
  ASSERT_TRUE(same_state(wire::from_msg(wire::to_msg(0, 0, 0.0, x)), x));
  core::Command c;
  c.thrust_n = std::numeric_limits<double>::quiet_NaN();
  const core::Command back = wire::from_msg(wire::to_msg(1, 2, c));
  EXPECT_TRUE(std::isnan(back.thrust_n));
  EXPECT_FALSE(core::is_finite(back));
}

TEST(Wire, CommandRoundTripIsBitExact) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-5.0, 5.0);
  for (int n = 0; n < 1000; ++n) {
    core::Command c;
    c.thrust_n = U(rng);
    c.torque_b = Eigen::Vector3d(U(rng), U(rng), U(rng));
    const msg::Command m = wire::to_msg(4, 17, c, 111, 222);
    EXPECT_EQ(m.id, 4u);
    EXPECT_EQ(m.step, 17u);
    EXPECT_EQ(m.state_stamp_ns, 111);
    EXPECT_EQ(m.stamp_ns, 222);
    const core::Command b = wire::from_msg(m);
    ASSERT_TRUE(same_bits(b.thrust_n, c.thrust_n));
    ASSERT_TRUE(same_vec(b.torque_b, c.torque_b));
  }
}

TEST(Wire, PlanRoundTripKeepsEveryField) {
  plan::VehiclePlan p;
  p.vehicle_id = 5;
  p.contact_w = Eigen::Vector3d(1.1, -2.2, 3.3);
  p.yaw_ref_rad = 0.7;
  for (int i = 0; i < 3; ++i) {
    plan::Phase ph;
    ph.t_start_s = 1.0 + i;
    ph.t_tbg_end_s = 2.5 + i;
    ph.orbit.center_w = Eigen::Vector3d(0.1 * i, 0.2, 0.3);
    ph.orbit.axis_a_w = Eigen::Vector3d(0.0, 0.0, -1.0);
    ph.orbit.axis_b_w = Eigen::Vector3d(0.0, 1.0, 0.0);
    ph.orbit.radius_m = 0.5 + i;
    ph.orbit.radius_rate_mps = 0.01 * i;
    ph.orbit.rate_radps = -1.3;
    ph.orbit.phase0_rad = 3.14159 / (i + 1);
    ph.orbit.climb_mps = 0.2;
    ph.orbit.t_ref_s = 5.0;
    ph.orbit.turns = 2.0;
    ph.orbit.ramp_s = 0.75;
    p.phases.push_back(ph);
  }
  wire::PlanHeader h;
  p.plan_id = 9;
  h.n_vehicles = 12;
  h.target_w = Eigen::Vector3d(1, 1, 1);
  const msg::Plan m = wire::to_msg(p, h);
  EXPECT_EQ(m.vehicle_id, 5u);
  EXPECT_EQ(m.plan_id, 9u);
  EXPECT_EQ(m.n_vehicles, 12u);
  EXPECT_EQ(m.n_phases, 3);
  EXPECT_EQ(m.t_b_s, 2.5);  // end of the first TBG window
  const plan::VehiclePlan b = wire::from_msg(m);
  EXPECT_EQ(b.vehicle_id, p.vehicle_id);
  EXPECT_EQ(b.plan_id, 9u);
  EXPECT_TRUE(same_vec(b.contact_w, p.contact_w));
  EXPECT_TRUE(same_bits(b.yaw_ref_rad, p.yaw_ref_rad));
  ASSERT_EQ(b.phases.size(), p.phases.size());
  for (std::size_t i = 0; i < p.phases.size(); ++i) {
    const auto &x = p.phases[i], &y = b.phases[i];
    EXPECT_TRUE(same_bits(x.t_start_s, y.t_start_s));
    EXPECT_TRUE(same_bits(x.t_tbg_end_s, y.t_tbg_end_s));
    EXPECT_TRUE(same_vec(x.orbit.center_w, y.orbit.center_w));
    EXPECT_TRUE(same_vec(x.orbit.axis_a_w, y.orbit.axis_a_w));
    EXPECT_TRUE(same_vec(x.orbit.axis_b_w, y.orbit.axis_b_w));
    for (auto [u, v] : {std::pair{x.orbit.radius_m, y.orbit.radius_m}, {x.orbit.radius_rate_mps, y.orbit.radius_rate_mps},
                        {x.orbit.rate_radps, y.orbit.rate_radps}, {x.orbit.phase0_rad, y.orbit.phase0_rad},
                        {x.orbit.climb_mps, y.orbit.climb_mps}, {x.orbit.t_ref_s, y.orbit.t_ref_s},
                        {x.orbit.turns, y.orbit.turns}, {x.orbit.ramp_s, y.orbit.ramp_s}})
      EXPECT_TRUE(same_bits(u, v));
  }
  // And back again: the message is a fixed point.
  EXPECT_TRUE(wire::to_msg(b, wire::header_of(m)) == m);
}

TEST(Wire, TooManyPhasesIsAnError) {
  plan::VehiclePlan p;
  p.phases.resize(msg::Plan::kMaxPhases + 1);
  EXPECT_THROW(wire::to_msg(p, wire::PlanHeader{}), wire::WireError);
  msg::Plan m;
  m.n_phases = msg::Plan::kMaxPhases + 1;
  EXPECT_THROW(wire::from_msg(m), wire::WireError);
}

TEST(Wire, SwarmChunksCoverEveryVehicleOnce) {
  std::mt19937_64 rng(3);
  for (std::size_t n : {1u, 31u, 32u, 33u, 100u}) {
    std::vector<core::VehicleState> xs(n);
    for (auto& x : xs) x = random_state(rng);
    std::vector<char> alive(n, 1);
    alive[n - 1] = 0;
    const std::size_t chunks = wire::swarm_chunks(n);
    EXPECT_EQ(chunks, (n + 31) / 32);
    std::vector<int> seen(n, 0);
    for (std::size_t c = 0; c < chunks; ++c) {
      const msg::SwarmState s = wire::to_swarm_chunk(static_cast<std::uint32_t>(c), 40, 0.04, xs, alive);
      EXPECT_EQ(s.n_total, n);
      EXPECT_EQ(s.step, 40u);
      for (std::uint32_t j = 0; j < s.count; ++j) {
        const auto& v = s.vehicles[j];
        ASSERT_LT(v.id, n);
        ++seen[v.id];
        EXPECT_EQ(v.alive, alive[v.id] ? 1 : 0);
        EXPECT_TRUE(same_state(wire::from_swarm_vehicle(v), xs[v.id]));
      }
    }
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "vehicle " << i << " of " << n;
  }
}

// The planner plans from the swarm's copy of the initial states: the plans
// must equal the in-process ones exactly, for every scenario.
TEST(Wire, PlansFromSwarmStatesEqualInProcessPlans) {
  for (const char* name : {"catch.yaml", "helix.yaml", "loops-xz.yaml", "loops-yz.yaml"}) {
    const scenario::Scenario s = scenario::load(std::string(KAIROS_SCENARIO_DIR) + "/" + name);
    for (std::size_t n : {std::size_t{2}, std::size_t{5}}) {
      const auto initial = scenario::initial_states(s, n, s.seed);
      const auto swarm = wire::to_swarm_chunk(0, 0, 0.0, initial);
      std::vector<core::VehicleState> received(n);
      for (std::uint32_t j = 0; j < swarm.count; ++j) received[swarm.vehicles[j].id] = wire::from_swarm_vehicle(swarm.vehicles[j]);
      const auto a = scenario::make_plans(s, initial);
      const auto b = scenario::make_plans(s, received);
      ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
      for (std::size_t i = 0; i < n; ++i) {
        const msg::Plan ma = wire::to_msg(a.vehicles[i], wire::PlanHeader{static_cast<std::uint32_t>(n), Eigen::Vector3d::Zero()});
        const msg::Plan mb = wire::to_msg(b.vehicles[i], wire::PlanHeader{static_cast<std::uint32_t>(n), Eigen::Vector3d::Zero()});
        EXPECT_TRUE(ma == mb) << name << " vehicle " << i;
        const plan::VehiclePlan back = wire::from_msg(mb);
        EXPECT_TRUE(wire::to_msg(back, wire::PlanHeader{static_cast<std::uint32_t>(n), Eigen::Vector3d::Zero()}) == ma);
      }
    }
  }
}

// ---- the field lists (generated from the IDL) drive equality and the pattern ----
namespace {

template <class T> struct IsStdArray : std::false_type {};
template <class T, std::size_t N> struct IsStdArray<std::array<T, N>> : std::true_type {};

// Calls leaf(path, x) for every scalar leaf x of m (message fields, array elements).
template <class T, class Leaf> void for_each_leaf(T& x, const std::string& path, Leaf&& leaf) {
  if constexpr (msg::kIsMessage<T>) {
    msg::for_each_field(x, [&](auto field, auto& member) { for_each_leaf(member, path + "." + field.name, leaf); });
  } else if constexpr (IsStdArray<T>::value) {
    for (std::size_t i = 0; i < x.size(); ++i) for_each_leaf(x[i], path + "[" + std::to_string(i) + "]", leaf);
  } else {
    static_assert(std::is_arithmetic_v<T>);
    leaf(path, x);
  }
}

// Changes the k-th leaf of m to another value of its type; returns its path
// ("" when m has fewer leaves).
template <class T> std::string bump_leaf(T& m, std::size_t k) {
  std::size_t i = 0;
  std::string hit;
  for_each_leaf(m, "", [&](const std::string& path, auto& x) {
    if (i++ != k) return;
    using U = std::decay_t<decltype(x)>;
    if constexpr (std::is_same_v<U, bool>) x = !x;
    else x = static_cast<U>(x + 1);
    hit = path.substr(1);
  });
  return hit;
}

template <class T> std::size_t leaf_count() {
  T m{};
  std::size_t n = 0;
  for_each_leaf(m, "", [&](const std::string&, auto&) { ++n; });
  return n;
}

template <class T> void expect_every_leaf_matters(const char* what, std::size_t index_leaf) {
  const T base = kairos::dds::pattern::make<T>(11);
  ASSERT_EQ(kairos::dds::pattern::mismatch(base), "") << what;
  const std::size_t n = leaf_count<T>();
  ASSERT_GT(n, 0u);
  for (std::size_t k = 0; k < n; ++k) {
    T changed = base;
    const std::string path = bump_leaf(changed, k);
    EXPECT_FALSE(changed == base) << what << "." << path << ": equality misses this field";
    EXPECT_TRUE(changed != base) << what << "." << path;
    const std::string report = kairos::dds::pattern::mismatch(changed);
    EXPECT_NE(report, "") << what << "." << path << ": the pattern check misses this field";
    // Changing the index field selects another pattern sample: some field differs, not necessarily this one.
    if (k != index_leaf) {
      EXPECT_NE(report.find("field " + path + " "), std::string::npos) << report << " (changed " << path << ")";
    }
  }
}

}  // namespace

TEST(WireFields, EqualityAndPatternSeeEveryField) {
  // index_leaf: position of the field index_of() reads (step / plan_id).
  expect_every_leaf_matters<msg::VehicleState>("VehicleState", 1);
  expect_every_leaf_matters<msg::Command>("Command", 1);
  expect_every_leaf_matters<msg::Plan>("Plan", 1);
  expect_every_leaf_matters<msg::SwarmState>("SwarmState", 1);
  expect_every_leaf_matters<msg::AgentStatus>("AgentStatus", 2);
}

TEST(WireFields, PatternGivesNeighbouringFieldsDistinctValues) {
  // A conversion that swaps two adjacent fields of the same type is caught only
  // if their pattern values differ: check every pair of adjacent double leaves.
  auto p = kairos::dds::pattern::make<msg::Plan>(3);
  std::vector<double> doubles;
  msg::for_each_field(p, [&](auto, const auto& member) {
    using M = std::decay_t<decltype(member)>;
    if constexpr (std::is_same_v<M, double>) doubles.push_back(member);
    if constexpr (std::is_same_v<M, std::array<double, 3>>) doubles.insert(doubles.end(), member.begin(), member.end());
  });
  ASSERT_GE(doubles.size(), 8u);
  for (std::size_t i = 1; i < doubles.size(); ++i) EXPECT_NE(doubles[i], doubles[i - 1]) << "leaf " << i;
}

TEST(WireFields, CppDefaultsFromTheIdl) {
  // "C++ default {1.0, 0.0, 0.0, 0.0}" in the IDL: a default state is a valid attitude.
  EXPECT_EQ(msg::VehicleState{}.q_wb, (std::array<double, 4>{1.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(msg::SwarmVehicle{}.q_wb, (std::array<double, 4>{1.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(msg::Plan::kMaxPhases, 4u);
  EXPECT_EQ(msg::SwarmState::kChunk, 32u);
  EXPECT_EQ(msg::AgentStatus::kNoteLen, 64u);
  std::size_t n = 0;
  msg::for_each_field(msg::Plan{}, [&](auto, const auto&) { ++n; });
  EXPECT_EQ(n, msg::kFieldCount<msg::Plan>);
}
