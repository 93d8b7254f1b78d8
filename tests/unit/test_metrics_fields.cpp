// Every per-vehicle and per-run figure the Recorder computes, each on a
// synthetic trajectory whose correct value is known by construction and
// chosen so that the plausible wrong definitions (the wrong reference point,
// the wrong phase, the wrong step, mean for RMS, yaw counted as tilt, ...)
// give a different number. full_flips has its own tests in test_recorder.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "kairos/core/quaternion.hpp"
#include "kairos/record/recorder.hpp"

#include "../support/plans.hpp"

using namespace kairos;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

using test::hold_plan;

// Drives a Recorder with per-step callbacks: state(i, k, t) and thrust(i, k).
struct Drive {
  std::vector<plan::VehiclePlan> plans;
  double dt_s = 0.01;
  std::uint64_t last_step = 100;
  template <class State, class Thrust>
  record::RunMetrics run(State state, Thrust thrust) const {
    record::RecorderOptions o;
    o.dt_s = dt_s;
    record::Recorder r(plans, o);
    std::vector<core::VehicleState> x(plans.size());
    std::vector<core::Command> c(plans.size());
    for (std::uint64_t k = 0; k <= last_step; ++k) {
      const double t = static_cast<double>(k) * dt_s;
      for (std::size_t i = 0; i < plans.size(); ++i) {
        x[i] = state(i, k, t);
        c[i].thrust_n = thrust(i, k);
      }
      r.record(k, x, x, c);
    }
    return r.finish();
  }
  template <class State>
  record::RunMetrics run(State state) const {
    return run(state, [](std::size_t, std::uint64_t) { return 4.9; });
  }
};

core::VehicleState at(const Eigen::Vector3d& p) {
  core::VehicleState s;
  s.p_w = p;
  return s;
}
}  // namespace

TEST(MetricsFields, IdIsThePlansVehicleId) {
  Drive d;
  d.plans = {hold_plan(7, {0, 0, 0}, 0.1), hold_plan(3, {5, 0, 0}, 0.1)};
  const auto m = d.run([](std::size_t i, std::uint64_t, double) { return at({5.0 * static_cast<double>(i), 0, 0}); });
  ASSERT_EQ(m.vehicles.size(), 2u);
  EXPECT_EQ(m.vehicles[0].id, 7u);
  EXPECT_EQ(m.vehicles[1].id, 3u);
}

TEST(MetricsFields, InitialErrorIsTheDistanceToTheContactPointAtStep0) {
  // The reference (hold at the origin) is not the contact point (1, 2, 3):
  // |p0 - contact| = |(0, 0, 4)| = 4, |p0 - ref| would be sqrt(59).
  plan::VehiclePlan vp = hold_plan(0, {0, 0, 0}, 0.5);
  vp.contact_w = {1, 2, 3};
  Drive d;
  d.plans = {vp};
  const auto m = d.run([](std::size_t, std::uint64_t k, double) {
    return at(k == 0 ? Eigen::Vector3d(1, 2, 7) : Eigen::Vector3d(9, 9, 9));
  });
  EXPECT_DOUBLE_EQ(m.vehicles[0].initial_error_m, 4.0);
}

TEST(MetricsFields, ArrivalErrorIsToTheContactPointAtTheFirstPhasesTb) {
  // Two phases: the first TBG window ends at t_b = 0.57 s (step 57: 0.57 / 0.01
  // is 56.99999999999999 in doubles, so truncation would take step 56), the
  // second at 0.8 s. The reference is 1 m from the contact point. Only step
  // 57 is 5 mm off the contact point (3-4-5); every other step 0.1 m.
  plan::VehiclePlan vp;
  vp.contact_w = {1, 1, 1};
  vp.phases.push_back({0.0, 0.57, plan::hold_at({2, 1, 1})});
  vp.phases.push_back({0.6, 0.8, plan::hold_at({2, 1, 1})});
  Drive d;
  d.plans = {vp};
  const auto m = d.run([](std::size_t, std::uint64_t k, double) {
    return at(k == 57 ? Eigen::Vector3d(1.003, 1.004, 1.0) : Eigen::Vector3d(1.0, 1.0, 1.1));
  });
  EXPECT_NEAR(m.vehicles[0].arrival_error_m, 0.005, 1e-15);
}

TEST(MetricsFields, ArrivalErrorStaysUnmeasuredWhenTheRunEndsBeforeTb) {
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 5.0)};
  const auto m = d.run([](std::size_t, std::uint64_t, double) { return at({0, 0, 0}); });
  EXPECT_EQ(m.vehicles[0].arrival_error_m, record::kUnlimited);
  EXPECT_EQ(m.vehicles[0].arrival_attitude_error_deg, record::kUnlimited);
}

TEST(MetricsFields, ArrivalAttitudeErrorIsTheGeodesicAngleToLevelAtYawRefAtTb) {
  // At t_b the attitude is yaw_ref followed by 0.25 rad about (0.6, 0, 0.8):
  // 0.25 rad = 14.32 deg from level at yaw_ref. The tilt of b3 alone is less
  // (the axis is mostly vertical), the angle to identity (ignoring yaw_ref)
  // more; every other step is 40 deg of pure yaw error.
  plan::VehiclePlan vp = hold_plan(0, {0, 0, 0}, 0.5);
  vp.yaw_ref_rad = 0.7;
  Drive d;
  d.plans = {vp};
  const auto m = d.run([](std::size_t, std::uint64_t k, double) {
    core::VehicleState s;
    s.q_wb = k == 50 ? core::quat_from_rpy(0, 0, 0.7) * Eigen::Quaterniond(Eigen::AngleAxisd(0.25, Eigen::Vector3d(0.6, 0, 0.8)))
                     : core::quat_from_rpy(0, 0, 0.7 + 40 * kDeg);
    return s;
  });
  EXPECT_NEAR(m.vehicles[0].arrival_attitude_error_deg, 0.25 / kDeg, 1e-9);
}

TEST(MetricsFields, RmsAndMaxAfterTbAreToTheActiveReferenceAfterTheLastTbgWindow) {
  // Phase 0 holds (0,0,1) with its window ending at 0.3 s; phase 1 from 0.5 s
  // flies a circle with its window ending at 0.6 s. Up to and including
  // 0.6 s the vehicle is 5 m off; after, it is off the circle's point by
  // 0.03 m and 0.04 m on alternate steps: RMS sqrt((0.03^2 + 0.04^2)/2) = 0.0353553 m (the mean
  // would be 0.035), max 0.04 m. Against the contact point or the first
  // phase's reference the errors would be about 1 m.
  plan::OrbitSpec circle;
  circle.center_w = {0, 0, 1};
  circle.radius_m = 1.0;
  circle.rate_radps = 2.0;
  plan::VehiclePlan vp;
  vp.contact_w = {0, 0, 1};
  vp.phases.push_back({0.0, 0.3, plan::hold_at({0, 0, 1})});
  vp.phases.push_back({0.5, 0.6, circle});
  Drive d;
  d.plans = {vp};
  d.last_step = 200;
  ASSERT_EQ(60 * 0.01, 0.6);  // step 60 is the window's end: not "after" it
  const auto m = d.run([&](std::size_t, std::uint64_t k, double t) {
    const Eigen::Vector3d ref = plan::sample(circle, t).p_w;
    if (k <= 60) return at(ref + Eigen::Vector3d(0, 0, 5));
    return at(ref + Eigen::Vector3d(0, 0, k % 2 ? 0.03 : 0.04));
  });
  EXPECT_NEAR(m.vehicles[0].rms_error_after_tb_m, std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2), 1e-12);
  EXPECT_NEAR(m.vehicles[0].max_error_after_tb_m, 0.04, 1e-12);
}

TEST(MetricsFields, RmsAndMaxAfterTbAreZeroWhenTheRunEndsInsideTheWindow) {
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 5.0)};
  const auto m = d.run([](std::size_t, std::uint64_t, double) { return at({0, 0, 3}); });
  EXPECT_EQ(m.vehicles[0].rms_error_after_tb_m, 0.0);
  EXPECT_EQ(m.vehicles[0].max_error_after_tb_m, 0.0);
}

TEST(MetricsFields, ThrustMinAndMaxArePerVehicleOverEveryStep) {
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 0.1), hold_plan(1, {5, 0, 0}, 0.1)};
  const auto m = d.run([](std::size_t i, std::uint64_t, double) { return at({5.0 * static_cast<double>(i), 0, 0}); },
                       [](std::size_t i, std::uint64_t k) {
                         if (i == 0) return k == 7 ? -0.5 : k == 13 ? 12.25 : 4.9;
                         return k == 0 ? 1.5 : k == 100 ? 9.75 : 4.0;  // first and last step count
                       });
  EXPECT_EQ(m.vehicles[0].thrust_min_n, -0.5);
  EXPECT_EQ(m.vehicles[0].thrust_max_n, 12.25);
  EXPECT_EQ(m.vehicles[1].thrust_min_n, 1.5);
  EXPECT_EQ(m.vehicles[1].thrust_max_n, 9.75);
}

TEST(MetricsFields, MaxTiltIsTheLargestAngleOfTheBodyZAxisFromVerticalIgnoringYaw) {
  // Yaw spins through 2.5 rad; the tilt (roll after yaw) peaks at 37 deg at
  // step 40. The attitude angle to identity would include the yaw.
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 0.1)};
  const auto m = d.run([](std::size_t, std::uint64_t k, double) {
    core::VehicleState s;
    const double tilt = (37.0 * kDeg) * std::exp(-std::pow((static_cast<double>(k) - 40.0) / 10.0, 2));
    s.q_wb = core::quat_from_rpy(0, 0, 2.5 * static_cast<double>(k) / 100.0) * core::quat_from_rpy(tilt, 0, 0);
    return s;
  });
  EXPECT_NEAR(m.vehicles[0].max_tilt_deg, 37.0, 1e-9);
}

TEST(MetricsFields, TakeoffDropIsTheDeepestFallBelowTheStartHeightInTheFirstSecond) {
  // Start at z = 0.4: down to 0.37 at 0.3 s (drop 0.03 m), up to 0.6, then at
  // 1.5 s down to 0 (outside the first second). Vehicle 1 only climbs: 0.
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 1}, 0.1), hold_plan(1, {5, 0, 1}, 0.1)};
  d.last_step = 200;
  const auto m = d.run([](std::size_t i, std::uint64_t k, double) {
    if (i == 1) return at({5, 0, 0.2 + 0.01 * static_cast<double>(k)});
    double z = 0.4;
    if (k == 30) z = 0.37;
    else if (k > 30 && k <= 100) z = 0.6;
    else if (k == 150) z = 0.0;
    return at({0, 0, z});
  });
  EXPECT_NEAR(m.vehicles[0].takeoff_drop_m, 0.03, 1e-12);
  EXPECT_EQ(m.vehicles[1].takeoff_drop_m, 0.0);
}

TEST(MetricsFields, DivergedLatchesOnFarFromTheReferenceSpinningOrNonFinite) {
  // 0: 50.5 m off its reference at one step only (then back): diverged.
  // 1: |omega| = 201 rad/s at one step. 2: NaN position at one step.
  // 3: infinite rate at one step. 4: 49.9 m off the reference and 199 rad/s
  //    all along, 100 m from its contact point: not diverged.
  std::vector<plan::VehiclePlan> plans;
  for (std::uint32_t i = 0; i < 5; ++i) plans.push_back(hold_plan(i, {10.0 * i, 0, 0}, 0.1));
  plans[4].contact_w = {40, 100, 0};
  Drive d;
  d.plans = plans;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto m = d.run([&](std::size_t i, std::uint64_t k, double) {
    core::VehicleState s = at({10.0 * static_cast<double>(i), 0, 0});
    const bool once = k == 50;
    if (i == 0 && once) s.p_w.z() = 50.5;
    if (i == 1 && once) s.omega_b = {0, 0, 201};
    if (i == 2 && once) s.p_w.x() = nan;
    if (i == 3 && once) s.omega_b.x() = inf;
    if (i == 4) {
      s.p_w.z() = 49.9;
      s.omega_b = {0, 199, 0};
    }
    return s;
  });
  EXPECT_TRUE(m.vehicles[0].diverged);
  EXPECT_TRUE(m.vehicles[1].diverged);
  EXPECT_TRUE(m.vehicles[2].diverged);
  EXPECT_TRUE(m.vehicles[3].diverged);
  EXPECT_FALSE(m.vehicles[4].diverged);
}

TEST(MetricsFields, MinSeparationIsTheSmallestPairwiseDistanceAndItsFirstTime) {
  // Three vehicles 3 m apart except: at step 42 vehicles 0 and 2 come within
  // 0.7 m, at step 80 again 0.7 m (a tie: the first time is kept), at step 90
  // vehicles 1 and 2 within 0.9 m.
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 0.1), hold_plan(1, {3, 0, 0}, 0.1), hold_plan(2, {6, 0, 0}, 0.1)};
  const auto m = d.run([](std::size_t i, std::uint64_t k, double) {
    Eigen::Vector3d p(3.0 * static_cast<double>(i), 0, 0);
    if (i == 2 && (k == 42 || k == 80)) p = {0, 0.7, 0};
    if (i == 2 && k == 90) p = {3, 0, 0.9};
    return at(p);
  });
  EXPECT_NEAR(m.min_separation_m, 0.7, 1e-15);
  EXPECT_NEAR(m.min_separation_t_s, 0.42, 1e-15);
}

TEST(MetricsFields, MinSeparationOfManyVehiclesFindsAPairThatIsNotNeighbourInX) {
  // 20 vehicles (the sweep-and-prune path): vehicle i at (0.3 i, 10 (i % 4), 0),
  // so the closest pairs are 1.2 m apart. At step 5 vehicle 7 moves to
  // (1.0, 20, 0.3), 0.5 m from vehicle 2 at (0.6, 20, 0), with vehicle 3
  // (x = 0.9) between them in x.
  Drive d;
  for (std::uint32_t i = 0; i < 20; ++i) d.plans.push_back(hold_plan(i, {0.3 * i, 10.0 * (i % 4), 0}, 0.1));
  d.last_step = 10;
  const auto m = d.run([](std::size_t i, std::uint64_t k, double) {
    if (i == 7 && k == 5) return at({1.0, 20.0, 0.3});
    return at({0.3 * static_cast<double>(i), 10.0 * static_cast<double>(i % 4), 0});
  });
  EXPECT_NEAR(m.min_separation_m, 0.5, 1e-12);
  EXPECT_NEAR(m.min_separation_t_s, 0.05, 1e-15);
}

TEST(MetricsFields, MinSeparationOfOneVehicleIsUnmeasured) {
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 0.1)};
  const auto m = d.run([](std::size_t, std::uint64_t, double) { return at({0, 0, 0}); });
  EXPECT_EQ(m.min_separation_m, record::kUnlimited);
}

TEST(MetricsFields, StepsAndSimTimeAreOfTheLastRecordedStep) {
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 0.1)};
  d.dt_s = 0.002;
  d.last_step = 1234;
  const auto m = d.run([](std::size_t, std::uint64_t, double) { return at({0, 0, 0}); });
  EXPECT_EQ(m.steps, 1235u);
  EXPECT_DOUBLE_EQ(m.sim_s, 1234 * 0.002);
}

TEST(MetricsFields, TransportFieldsAreLeftToTheSimNode) {
  // The Recorder sees only states and commands: late, missing and rejected
  // commands and losses start at zero / not lost for the node to fill in.
  Drive d;
  d.plans = {hold_plan(0, {0, 0, 0}, 0.1)};
  const auto m = d.run([](std::size_t, std::uint64_t, double) { return at({0, 0, 0}); });
  const auto& v = m.vehicles[0];
  EXPECT_EQ(v.late_commands, 0u);
  EXPECT_EQ(v.missing_commands, 0u);
  EXPECT_EQ(v.rejected_commands, 0u);
  EXPECT_FALSE(v.lost);
  EXPECT_TRUE(v.lost_reason.empty());
}

// meets(): each criterion on its own, at its bound (passes: bounds are
// inclusive) and just past it (fails, with the reason named).
namespace {
record::RunMetrics good_run() {
  record::RunMetrics m;
  m.vehicles.resize(2);
  for (std::uint32_t i = 0; i < 2; ++i) {
    auto& v = m.vehicles[i];
    v.id = i;
    v.initial_error_m = 2.0;
    v.arrival_error_m = 0.004;
    v.rms_error_after_tb_m = 0.003;
    v.full_flips = 4;
  }
  m.min_separation_m = 0.5;
  return m;
}
record::SuccessCriteria criteria() {
  record::SuccessCriteria c;
  c.arrival_error_max_m = 0.004;
  c.arrival_ratio_max = 0.002;
  c.rms_after_tb_max_m = 0.003;
  c.min_full_flips = 4;
  c.safety_distance_m = 0.5;
  return c;
}
void expect_fails(const record::RunMetrics& m, const record::SuccessCriteria& c, const std::string& reason) {
  std::string why;
  EXPECT_FALSE(record::meets(m, c, &why)) << reason;
  EXPECT_NE(why.find(reason), std::string::npos) << why;
}
}  // namespace

TEST(MetricsSuccess, EveryCriterionAtItsBoundPassesAndPastItFailsNamingIt) {
  std::string why = "stale";
  EXPECT_TRUE(record::meets(good_run(), criteria(), &why));
  EXPECT_TRUE(why.empty());
  {
    auto m = good_run();
    m.vehicles[1].arrival_error_m = 0.0041;
    auto c = criteria();
    c.arrival_ratio_max = record::kUnlimited;
    expect_fails(m, c, "vehicle 1: arrival error");
  }
  {
    auto m = good_run();
    m.vehicles[0].initial_error_m = 1.0;  // e(t_b)/e0 = 0.004 > 0.002
    expect_fails(m, criteria(), "vehicle 0: e(t_b)/e0 above");
  }
  {
    auto m = good_run();
    m.vehicles[1].rms_error_after_tb_m = 0.0031;
    expect_fails(m, criteria(), "vehicle 1: RMS error after t_b");
  }
  {
    auto m = good_run();
    m.vehicles[0].full_flips = 3;
    expect_fails(m, criteria(), "vehicle 0: 3 full flips, fewer than 4");
  }
  {
    auto m = good_run();
    m.min_separation_m = 0.4999;
    expect_fails(m, criteria(), "min separation");
  }
  {
    auto m = good_run();
    m.vehicles[1].diverged = true;
    expect_fails(m, criteria(), "vehicle 1: diverged");
  }
  {
    auto m = good_run();
    m.vehicles[0].lost = true;
    m.vehicles[0].lost_reason = "no command for 2 s";
    expect_fails(m, criteria(), "vehicle 0: lost (no command for 2 s)");
  }
}

TEST(MetricsSuccess, UnsetBoundsAreNotCheckedAndUnmeasuredFiguresFailSetOnes) {
  record::RunMetrics m = good_run();
  m.vehicles[0].arrival_error_m = record::kUnlimited;  // the run ended before t_b
  m.vehicles[0].rms_error_after_tb_m = 7.0;
  m.vehicles[0].full_flips = 0;
  m.min_separation_m = 0.01;
  EXPECT_TRUE(record::meets(m, record::SuccessCriteria{}));
  record::SuccessCriteria c;
  c.arrival_error_max_m = 1.0;
  expect_fails(m, c, "vehicle 0: arrival error");
  m.vehicles[0].arrival_error_m = std::numeric_limits<double>::quiet_NaN();
  expect_fails(m, c, "vehicle 0: arrival error");
}

TEST(MetricsSuccess, SeparationIsCheckedOnlyWithTwoOrMoreVehicles) {
  record::RunMetrics one;
  one.vehicles.resize(1);  // min_separation_m stays unmeasured (infinite)
  one.min_separation_m = 0.0;
  record::SuccessCriteria c;
  c.safety_distance_m = 0.3;
  EXPECT_TRUE(record::meets(one, c));
  record::RunMetrics two = one;
  two.vehicles.resize(2);
  expect_fails(two, c, "min separation 0.000000 m below the safety distance");
}
