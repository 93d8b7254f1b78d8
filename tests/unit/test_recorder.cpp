#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "kairos/core/quaternion.hpp"
#include "kairos/record/recorder.hpp"

#include "../support/plans.hpp"

using namespace kairos;

namespace {
constexpr double kPi = 3.14159265358979323846;
using test::hold_plan;
}  // namespace

TEST(Recorder, ArrivalErrorIsTakenAtTheStepOfTb) {
  record::RecorderOptions o;
  o.dt_s = 0.01;
  record::Recorder r({hold_plan(0, {0, 0, 1}, 0.5)}, o);
  std::vector<core::VehicleState> x(1);
  std::vector<core::Command> c(1);
  for (std::uint64_t k = 0; k <= 100; ++k) {
    x[0].p_w = {0.0, 0.0, 1.0 + (k == 50 ? 0.003 : 0.1)};  // 3 mm off exactly at t_b
    r.record(k, x, x, c);
  }
  const auto m = r.finish();
  EXPECT_NEAR(m.vehicles[0].arrival_error_m, 0.003, 1e-12);
  EXPECT_NEAR(m.vehicles[0].rms_error_after_tb_m, 0.1, 1e-12);
  EXPECT_NEAR(m.vehicles[0].initial_error_m, 0.1, 1e-12);
}

TEST(Recorder, CountsFullFlipsOfTheThrustAxisAndIgnoresWobble) {
  record::RecorderOptions o;
  o.dt_s = 0.001;
  record::Recorder r({hold_plan(0, {0, 0, 0}, 0.1), hold_plan(1, {5, 0, 0}, 0.1)}, o);
  std::vector<core::VehicleState> x(2);
  std::vector<core::Command> c(2);
  x[1].p_w = {5, 0, 0};
  const int steps = 10000;
  for (int k = 0; k <= steps; ++k) {
    const double angle = 2 * kPi * 3.5 * k / steps;  // 3.5 turns about x: the 4th ends inverted, not a flip
    x[0].q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
    x[1].q_wb = core::quat_from_rpy(0.3 * std::sin(k * 0.01), 0.3 * std::cos(k * 0.013), 0.0);  // wobble
    r.record(static_cast<std::uint64_t>(k), x, x, c);
  }
  const auto m = r.finish();
  EXPECT_EQ(m.vehicles[0].full_flips, 3);
  EXPECT_EQ(m.vehicles[1].full_flips, 0);
  EXPECT_NEAR(m.vehicles[0].max_tilt_deg, 180.0, 0.1);
  EXPECT_NEAR(m.min_separation_m, 5.0, 1e-12);
}

namespace {
// The attitude of a vehicle that flies `ref` perfectly with zero heading:
// the minimal rotation from e_z onto the thrust axis the reference needs.
Eigen::Quaterniond ideal_attitude(const plan::RefSample& ref) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), record::ideal_thrust_axis(ref));
}
// Flies every plan perfectly (true state = reference, attitude = ideal) for
// `duration_s` at `dt_s`, returns the figures.
record::RunMetrics fly_perfectly(const std::vector<plan::VehiclePlan>& plans, double dt_s, double duration_s) {
  record::RecorderOptions o;
  o.dt_s = dt_s;
  record::Recorder r(plans, o);
  std::vector<core::VehicleState> x(plans.size());
  std::vector<core::Command> c(plans.size());
  const auto steps = static_cast<std::uint64_t>(std::llround(duration_s / dt_s));
  for (std::uint64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt_s;
    for (std::size_t i = 0; i < plans.size(); ++i) {
      const plan::RefSample ref = plan::sample(plans[i].phases[plans[i].active_phase(t)].orbit, t);
      x[i].p_w = ref.p_w;
      x[i].v_w = ref.v_w;
      x[i].q_wb = ideal_attitude(ref);
    }
    r.record(k, x, x, c);
  }
  return r.finish();
}
plan::VehiclePlan orbit_plan(std::uint32_t id, const plan::OrbitSpec& orbit) {
  plan::VehiclePlan vp;
  vp.vehicle_id = id;
  vp.contact_w = orbit.center_w;
  vp.phases.push_back({0.0, 0.0, orbit});
  return vp;
}
}  // namespace

// catch.yaml's circle (radius 0.5 m, 1 rad/s) flown for 30 000 s. The thrust
// axis cones 2.9 deg about e_z and never leaves the upright cone: 0 flips. A
// counter that sums the rotation vector of b3 step by step fails here: the
// sum's e_z part grows by rate * sin^2(tilt) = 2.6e-3 rad/s, 12 "turns" in
// 30 000 s.
TEST(Recorder, ALongCircleHasNoFlips) {
  plan::OrbitSpec circle;
  circle.center_w = {1, 1, 1};
  circle.radius_m = 0.5;
  circle.rate_radps = 1.0;
  plan::OrbitSpec fast = circle;  // 2 m at 2 rad/s, 39 deg of tilt: 381 "turns" of that sum in 3000 s
  fast.radius_m = 2.0;
  fast.rate_radps = 2.0;
  const auto m = fly_perfectly({orbit_plan(0, circle)}, 0.05, 30000.0);
  EXPECT_EQ(m.vehicles[0].full_flips, 0);
  EXPECT_NEAR(m.vehicles[0].max_tilt_deg, std::atan(0.5 / core::kGravity) * 180 / kPi, 1e-6);
  const auto f = fly_perfectly({orbit_plan(0, fast)}, 0.01, 3000.0);
  EXPECT_EQ(f.vehicles[0].full_flips, 0);
  EXPECT_NEAR(f.vehicles[0].max_tilt_deg, std::atan(8.0 / core::kGravity) * 180 / kPi, 1e-6);
}

// A long hover whose attitude wobbles: a slow 3 deg coning plus a seeded
// random walk bounded to +-10 deg (25 "turns" of that sum in 20 000 s),
// and short banks past 60 deg that stay far from inverted.
TEST(Recorder, ALongWobblingHoverHasNoFlips) {
  record::RecorderOptions o;
  o.dt_s = 0.01;
  record::Recorder r({hold_plan(0, {0, 0, 1}, 0.1)}, o);
  std::vector<core::VehicleState> x(1);
  std::vector<core::Command> c(1);
  x[0].p_w = {0, 0, 1};
  std::uint64_t lcg = 12345;
  auto uniform = [&lcg] {  // deterministic, in [-1, 1)
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(lcg >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  };
  double walk_r = 0.0, walk_p = 0.0;
  const double tilt = 3.0 * kPi / 180;
  for (std::uint64_t k = 0; k <= 2000000; ++k) {
    const double t = static_cast<double>(k) * o.dt_s;
    walk_r = std::clamp(walk_r + 2e-3 * uniform(), -0.17, 0.17);
    walk_p = std::clamp(walk_p + 2e-3 * uniform(), -0.17, 0.17);
    // Every 1000 s a 1 s bank to 100 deg and back (outside the upright cone, not inverted).
    const double bank = std::fmod(t, 1000.0) < 1.0 ? (100.0 * kPi / 180) * std::sin(kPi * std::fmod(t, 1000.0)) : 0.0;
    x[0].q_wb = core::quat_from_rpy(tilt * std::cos(0.5 * t) + walk_r + bank, tilt * std::sin(0.5 * t) + walk_p, 0.3 * t);
    r.record(k, x, x, c);
  }
  const auto m = r.finish();
  EXPECT_EQ(m.vehicles[0].full_flips, 0);
  EXPECT_GT(m.vehicles[0].max_tilt_deg, 95.0);  // the banks did leave the upright cone
  EXPECT_LT(m.vehicles[0].max_tilt_deg, 115.0);
}

// loops-yz.yaml and loops-xz.yaml's reference (4 loops of radius 1 m at
// 4.2 rad/s, rate ramps of 0.5 s) flown perfectly: 4 flips in either plane,
// and in a loop plane at an arbitrary heading.
TEST(Recorder, FourVerticalLoopsAreFourFlipsInAnyVerticalPlane) {
  std::vector<plan::VehiclePlan> plans;
  for (std::uint32_t i = 0; i < 3; ++i) {
    plan::OrbitSpec loop;
    loop.center_w = {2.0 * i, 0.0, 2.0};
    loop.axis_a_w = -Eigen::Vector3d::UnitZ();
    loop.axis_b_w = i == 0 ? Eigen::Vector3d::UnitY() : i == 1 ? Eigen::Vector3d::UnitX()
                                                                : Eigen::Vector3d(std::cos(0.4), std::sin(0.4), 0.0);
    loop.radius_m = 1.0;
    loop.rate_radps = 4.2;
    loop.t_ref_s = 2.0;
    loop.turns = 4;
    loop.ramp_s = 0.5;
    plans.push_back(orbit_plan(i, loop));
  }
  const auto m = fly_perfectly(plans, 0.001, 12.0);
  for (const auto& v : m.vehicles) {
    EXPECT_EQ(v.full_flips, 4) << "vehicle " << v.id;
    EXPECT_NEAR(v.max_tilt_deg, 180.0, 0.5) << "vehicle " << v.id;
  }
}

namespace {
// Full flips of one vehicle whose thrust axis follows `b3(k)` for k = 0..steps.
template <class F>
int flips_of(F b3, int steps) {
  record::RecorderOptions o;
  record::Recorder r({hold_plan(0, {0, 0, 0}, 0.1)}, o);
  std::vector<core::VehicleState> x(1);
  std::vector<core::Command> c(1);
  for (int k = 0; k <= steps; ++k) {
    x[0].q_wb = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b3(k).normalized());
    r.record(static_cast<std::uint64_t>(k), x, x, c);
  }
  return r.finish().vehicles[0].full_flips;
}
// b3 at angle `a` [rad] from e_z in the vertical plane through horizontal direction `h`.
Eigen::Vector3d tilted(double a, const Eigen::Vector3d& h = Eigen::Vector3d::UnitY()) {
  return std::sin(a) * h + std::cos(a) * Eigen::Vector3d::UnitZ();
}
}  // namespace

TEST(Recorder, PitchingOverPastInvertedAndBackTheSameWayIsNotAFlip) {
  // 0 -> 170 deg -> 0 in one plane, five times.
  EXPECT_EQ(flips_of([](int k) { return tilted((170.0 * kPi / 180) * std::sin(kPi * k / 2000.0) * std::sin(kPi * k / 2000.0)); }, 10000),
            0);
}

TEST(Recorder, ASteepBankedTurnIsNotAFlip) {
  // b3 tilts to 80 deg (out of the upright cone, never near inverted), swings
  // 2.5 times round e_z there and comes back upright from the side opposite
  // to the one it left by: no flip, it was never inverted.
  constexpr double kDeg = kPi / 180;
  EXPECT_EQ(flips_of([](int k) {
              const double tilt = 80 * kDeg * std::sin(kPi * k / 6000.0);
              const double azimuth = k < 1000 ? 0.0 : k < 5000 ? 2 * kPi * 2.5 * (k - 1000) / 4000.0 : 2 * kPi * 2.5;
              return tilted(tilt, Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0.0));
            }, 6000),
            0);
}

TEST(Recorder, JitterAtEitherConeBoundaryCountsOnce) {
  // Over to 110 deg, 500 steps of +-15 deg jitter there (across the 120 deg
  // boundary of the inverted cone every step), on over the top to 300 deg,
  // 500 steps of +-5 deg jitter there (across the upright cone's boundary at
  // 300 = -60 deg every step), then upright: exactly one flip. The same
  // without going over the top (back from 110 deg with the jitter at +60
  // deg): none.
  constexpr double kDeg = kPi / 180;
  auto path = [](bool over_the_top) {
    return [over_the_top](int k) {
      const double sign = (k % 2) ? 1.0 : -1.0;
      if (k < 500) return tilted(110 * kDeg * k / 500.0);
      if (k < 1000) return tilted((110 + 15 * sign) * kDeg);
      const double far = over_the_top ? 300.0 : 60.0;
      if (k < 1500) return tilted((110 + (far - 110) * (k - 1000) / 500.0) * kDeg);
      if (k < 2000) return tilted((far + 5 * sign) * kDeg);
      return tilted(over_the_top ? 2 * kPi : 0.0);
    };
  };
  EXPECT_EQ(flips_of(path(true), 2100), 1);
  EXPECT_EQ(flips_of(path(false), 2100), 0);
}

TEST(Recorder, AFlipUnderWayAtTheStartOrTheEndIsNotCounted) {
  // Starts inverted, turns upright: half a flip.
  EXPECT_EQ(flips_of([](int k) { return tilted(kPi * (1.0 + k / 1000.0)); }, 1000), 0);
  // Upright, two full turns, then half a turn more: ends inverted.
  EXPECT_EQ(flips_of([](int k) { return tilted(2 * kPi * 2.5 * k / 5000.0, Eigen::Vector3d(0.6, 0.8, 0.0)); }, 5000), 2);
}

TEST(Recorder, MeetsNamesTheFirstFailedCriterion) {
  record::RunMetrics m;
  m.vehicles.resize(2);
  m.vehicles[1].id = 1;
  m.vehicles[0].arrival_error_m = 0.001;
  m.vehicles[1].arrival_error_m = 0.009;
  m.min_separation_m = 1.0;
  record::SuccessCriteria c;
  c.arrival_error_max_m = 0.005;
  std::string why;
  EXPECT_FALSE(record::meets(m, c, &why));
  EXPECT_NE(why.find("vehicle 1: arrival error"), std::string::npos) << why;
  m.vehicles[1].arrival_error_m = 0.002;
  EXPECT_TRUE(record::meets(m, c, &why));
  m.vehicles[0].lost = true;
  m.vehicles[0].lost_reason = "agent process exited";
  EXPECT_FALSE(record::meets(m, c, &why));
  EXPECT_NE(why.find("lost (agent process exited)"), std::string::npos);
}

TEST(Recorder, CsvHasOneRowPerLoggedStepAndVehicle) {
  const std::string path = ::testing::TempDir() + "/kairos_rec.csv";
  {
    record::RecorderOptions o;
    o.csv_path = path;
    o.log_every = 10;
    record::Recorder r({hold_plan(0, {0, 0, 0}, 0.1), hold_plan(1, {1, 0, 0}, 0.1)}, o);
    std::vector<core::VehicleState> x(2);
    std::vector<core::Command> c(2);
    for (std::uint64_t k = 0; k < 100; ++k) r.record(k, x, x, c);
    r.finish();
  }
  std::ifstream f(path);
  std::string line;
  int lines = 0;
  while (std::getline(f, line)) ++lines;
  EXPECT_EQ(lines, 1 + 10 * 2);
  std::remove(path.c_str());
}
