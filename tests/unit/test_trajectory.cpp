#include <gtest/gtest.h>

#include <cmath>

#include "kairos/plan/trajectory.hpp"

using kairos::plan::OrbitSpec;
using kairos::plan::sample;

namespace {
constexpr double kPi = 3.14159265358979323846;

OrbitSpec loop_yz() {
  OrbitSpec o;
  o.center_w = {0, 0, 2};
  o.axis_a_w = {0, 0, -1};
  o.axis_b_w = {0, 1, 0};
  o.radius_m = 1.0;
  o.rate_radps = 4.2;
  o.t_ref_s = 2.0;
  o.turns = 4;
  o.ramp_s = 0.5;
  return o;
}

// Central differences with h = 1e-5 s have truncation error ~h^2 |x'''| and
// round-off ~1e-16 / h; 1e-6 relative to the magnitudes here is ample.
void expect_derivatives_consistent(const OrbitSpec& o, double t) {
  const double h = 1e-5;
  const auto a = sample(o, t - h), b = sample(o, t), c = sample(o, t + h);
  EXPECT_LT(((c.p_w - a.p_w) / (2 * h) - b.v_w).norm(), 1e-6 * (1 + b.v_w.norm())) << "t = " << t;
  EXPECT_LT(((c.v_w - a.v_w) / (2 * h) - b.a_w).norm(), 1e-5 * (1 + b.a_w.norm())) << "t = " << t;
}
}  // namespace

TEST(Trajectory, HoldStaysAtItsPointWithZeroVelocity) {
  const auto s = sample(kairos::plan::hold_at({1, 2, 3}), 7.0);
  EXPECT_EQ(s.p_w, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.v_w, Eigen::Vector3d::Zero());
}

TEST(Trajectory, PaperCircleMatchesSectionVA) {
  // x_d = 0.5 cos(t - 5 + pi) + 1, y_d = 0.5 sin(t - 5 + pi) + 1, z_d = 1.
  OrbitSpec o;
  o.center_w = {1, 1, 1};
  o.radius_m = 0.5;
  o.rate_radps = 1.0;
  o.phase0_rad = kPi;
  o.t_ref_s = 5.0;
  for (double t : {5.0, 6.3, 9.9}) {
    const auto s = sample(o, t);
    EXPECT_NEAR(s.p_w.x(), 0.5 * std::cos(t - 5 + kPi) + 1, 1e-12);
    EXPECT_NEAR(s.p_w.y(), 0.5 * std::sin(t - 5 + kPi) + 1, 1e-12);
    EXPECT_NEAR(s.p_w.z(), 1.0, 1e-12);
    EXPECT_NEAR(s.v_w.x(), -0.5 * std::sin(t - 5 + kPi), 1e-12);
  }
}

TEST(Trajectory, VelocityAndAccelerationAreTheDerivativesOfPosition) {
  OrbitSpec helix;
  helix.radius_m = 0.5;
  helix.radius_rate_mps = 0.05;
  helix.rate_radps = 1.0;
  helix.climb_mps = 0.2;
  for (double t : {0.3, 2.0, 7.5}) expect_derivatives_consistent(helix, t);
  // Loop: inside the ramp-up, the hold and the ramp-down.
  for (double t : {2.1, 2.4, 4.0, 8.2}) expect_derivatives_consistent(loop_yz(), t);
}

TEST(Trajectory, LoopTurnsExactlyFourTimesAndStopsAtTheBottom) {
  const OrbitSpec o = loop_yz();
  const double end = 2.0 + 8 * kPi / 4.2 + 0.5;  // ramps add half a ramp each way
  const auto before = sample(o, 1.0), after = sample(o, end + 1.0);
  EXPECT_LT((before.p_w - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((after.p_w - Eigen::Vector3d(0, 0, 1)).norm(), 1e-9);
  EXPECT_LT(after.v_w.norm(), 1e-12);
  // The top is passed four times at full speed: centripetal > g there.
  const auto top = sample(o, 2.0 + 0.5 + (kPi - 4.2 * 0.25) / 4.2);
  EXPECT_NEAR(top.p_w.z(), 3.0, 1e-9);
  EXPECT_GT(top.v_w.squaredNorm() / 1.0, 9.81);
}

TEST(Trajectory, ActivePhaseIsTheLastOneStarted) {
  kairos::plan::VehiclePlan vp;
  vp.phases = {{0.0, 5.0, {}}, {5.0, 8.0, {}}};
  EXPECT_EQ(vp.active_phase(-1.0), 0u);
  EXPECT_EQ(vp.active_phase(4.999), 0u);
  EXPECT_EQ(vp.active_phase(5.0), 1u);
  EXPECT_DOUBLE_EQ(vp.last_tbg_end_s(), 8.0);
}
