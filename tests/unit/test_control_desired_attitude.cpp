// Desired attitude from u (54) with the carried frame (departure from (55)-(58)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kairos/control/desired_attitude.hpp"
#include "kairos/core/quaternion.hpp"
#include "kairos/plan/trajectory.hpp"

namespace {

using kairos::control::DesiredAttitude;
using kairos::control::DesiredAttitudeParams;
constexpr double kPi = 3.14159265358979323846;
constexpr double kMass = 0.5, kG = 9.81;

kairos::plan::OrbitSpec vertical_loop(const Eigen::Vector3d& b) {
  kairos::plan::OrbitSpec o;
  o.center_w = Eigen::Vector3d(0, 0, 3);
  o.axis_a_w = -Eigen::Vector3d::UnitZ();
  o.axis_b_w = b;
  o.radius_m = 1.0;
  o.rate_radps = 4.2;  // r w^2 = 17.6 m/s^2 > g: thrust inverted at the top
  o.turns = 4;
  o.ramp_s = 0.5;
  o.t_ref_s = 0.2;
  return o;
}

// Ideal u of the loop: m (a_d + g e_z), and its exact derivative by central
// differences of the closed-form reference (h = 1e-6 s).
Eigen::Vector3d u_of(const kairos::plan::OrbitSpec& o, double t) {
  return kMass * (kairos::plan::sample(o, t).a_w + Eigen::Vector3d(0, 0, kG));
}

void fly_loop(const Eigen::Vector3d& plane_b, const char* name) {
  const auto orbit = vertical_loop(plane_b);
  DesiredAttitude des;
  const double dt = 1e-3;
  const double t_end = orbit.t_ref_s + 8 * kPi / orbit.rate_radps + orbit.ramp_s + 0.3;
  const Eigen::Vector3d n = orbit.axis_a_w.cross(orbit.axis_b_w);  // loop normal
  Eigen::Quaterniond prev = Eigen::Quaterniond::Identity();
  double turned = 0.0, max_step = 0.0, max_rate_mismatch = 0.0, max_b3_err = 0.0;
  Eigen::Vector3d b3_prev = Eigen::Vector3d::UnitZ(), omega_prev = Eigen::Vector3d::Zero();
  for (int k = 0; k * dt < t_end; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d u = u_of(orbit, t);
    const Eigen::Vector3d ud = (u_of(orbit, t + 1e-6) - u_of(orbit, t - 1e-6)) / 2e-6;
    const auto& out = des.update(u, ud, 0.0, dt);
    ASSERT_FALSE(out.holding);
    const Eigen::Vector3d b3 = out.q_d * Eigen::Vector3d::UnitZ();
    max_b3_err = std::max(max_b3_err, (b3 - u.normalized()).norm());
    if (k > 0) {
      const double step = kairos::core::attitude_angle(prev, out.q_d);
      max_step = std::max(max_step, step);
      // omega_d is the rate of q_d: log(q_prev* q) / dt (desired body frame)
      // is the mean rate over the step, compared with the mean of omega_d at
      // both ends (trapezoid, O(dt^2)).
      const Eigen::Vector3d fd = kairos::core::quat_log(prev.conjugate() * out.q_d) / dt;
      max_rate_mismatch = std::max(max_rate_mismatch, (fd - 0.5 * (out.omega_d + omega_prev)).norm());
      // Signed rotation of b3 about the loop normal.
      turned += std::atan2(n.dot(b3_prev.cross(b3)), b3_prev.dot(b3));
    }
    // Sign continuity of q_d itself (not only of the attitude).
    if (k > 0) {
      ASSERT_GT(prev.coeffs().dot(out.q_d.coeffs()), 0.99) << name << " t " << t;
    }
    omega_prev = out.omega_d;
    prev = out.q_d;
    b3_prev = b3;
  }
  // Thrust direction turns 360 deg four times (one per loop) within 1 %.
  EXPECT_NEAR(std::fabs(turned), 4 * 2 * kPi, 0.01 * 8 * kPi) << name;
  // No jump: the largest per-step change is the fastest b3 rate of the loop,
  // below 12 rad/s * 1 ms (thrust-direction rate peaks near the top where
  // |u| is smallest), far below any flip (pi).
  EXPECT_LT(max_step, 12.0 * dt) << name;
  // q_d follows u / |u| exactly (the tilt-rate limit never binds here).
  EXPECT_LT(max_b3_err, 1e-9) << name;
  // omega_d agrees with the finite-difference rate of q_d to O(dt^2) times the
  // angular jerk (~1e4 rad/s^3 at the ramps): 0.01 rad/s, 1e-3 of the 8 rad/s peak.
  EXPECT_LT(max_rate_mismatch, 0.01) << name;
  std::printf("[ figures  ] %s: max q_d step %.4f rad, omega_d vs finite difference %.2e rad/s\n", name, max_step,
              max_rate_mismatch);
  // Heading restored after the loops: body x is back on the reference e_x.
  EXPECT_GT((prev * Eigen::Vector3d::UnitX()).dot(Eigen::Vector3d::UnitX()), 1.0 - 1e-6) << name;
}

}  // namespace

TEST(DesiredAttitude, StaysContinuousThroughFourLoopsInTheYzPlane) { fly_loop(Eigen::Vector3d::UnitY(), "y-z"); }

TEST(DesiredAttitude, StaysContinuousThroughFourLoopsInTheXzPlane) {
  // The x-z loop points the thrust along the heading (e_x) twice per turn:
  // a frame built from b3 and a fixed heading is singular there.
  fly_loop(Eigen::Vector3d::UnitX(), "x-z");
}

TEST(DesiredAttitude, HoldsTheDesiredAttitudeWhileThrustIsPracticallyZero) {
  DesiredAttitude des;
  const auto& o0 = des.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(5, 5, 5), 0.7, 1e-3);
  EXPECT_TRUE(o0.holding);
  // Starts upright at the heading reference.
  EXPECT_LT(kairos::core::attitude_angle(o0.q_d, kairos::core::quat_from_rpy(0, 0, 0.7)), 1e-12);
  EXPECT_EQ(o0.omega_d.norm(), 0.0);
  const Eigen::Quaterniond held = o0.q_d;
  // A tiny u in any direction (below thrust_zero_n) does not move q_d.
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d u = 0.5 * DesiredAttitudeParams{}.thrust_zero_n *
                              Eigen::Vector3d(std::cos(k), std::sin(k), -0.3).normalized();
    const auto& o = des.update(u, Eigen::Vector3d(1, -1, 0), 0.7, 1e-3);
    EXPECT_TRUE(o.holding);
    EXPECT_EQ(o.q_d.coeffs(), held.coeffs());
    EXPECT_EQ(o.omega_d.norm(), 0.0);
    EXPECT_NEAR(o.thrust_n, u.norm(), 1e-15);
  }
  // Once |u| is real, q_d follows it.
  for (int k = 0; k < 200; ++k) des.update(Eigen::Vector3d(0, 2, 5), Eigen::Vector3d::Zero(), 0.7, 1e-3);
  EXPECT_FALSE(des.output().holding);
  EXPECT_LT(((des.output().q_d * Eigen::Vector3d::UnitZ()) - Eigen::Vector3d(0, 2, 5).normalized()).norm(), 1e-9);
}

TEST(DesiredAttitude, PullsTheHeadingBackOnlyWhileUpright) {
  DesiredAttitudeParams p;
  DesiredAttitude des(p);
  des.reset_to(Eigen::Quaterniond::Identity());
  // Upright, heading reference 0.5 rad away: turns toward it at the limited rate.
  const Eigen::Vector3d u(0, 0, 5);
  const auto& o = des.update(u, Eigen::Vector3d::Zero(), 0.5, 1e-3);
  EXPECT_NEAR(o.heading_rate, std::min(p.heading_rate_max, p.heading_gain * std::sin(0.5)), 1e-12);
  EXPECT_NEAR(o.omega_d.z(), o.heading_rate, 1e-12);
  for (int k = 0; k < 5000; ++k) des.update(u, Eigen::Vector3d::Zero(), 0.5, 1e-3);
  EXPECT_LT(kairos::core::attitude_angle(des.output().q_d, kairos::core::quat_from_rpy(0, 0, 0.5)), 1e-3);
  // Inverted (b3 down): no pull-back at all.
  DesiredAttitude inv(p);
  inv.reset_to(kairos::core::quat_from_rpy(kPi, 0, 0));
  const auto& oi = inv.update(Eigen::Vector3d(0, 0, -5), Eigen::Vector3d::Zero(), 1.0, 1e-3);
  EXPECT_EQ(oi.heading_rate, 0.0);
  EXPECT_LT(kairos::core::attitude_angle(oi.q_d, kairos::core::quat_from_rpy(kPi, 0, 0)), 1e-12);
}

TEST(DesiredAttitude, LimitsTheTiltRateWhenUFlipsDirection) {
  DesiredAttitudeParams p;
  DesiredAttitude des(p);
  des.reset_to(Eigen::Quaterniond::Identity());
  // u jumps to horizontal: b3 turns at tilt_rate_max, never in one step.
  const auto& o = des.update(Eigen::Vector3d(5, 0, 0), Eigen::Vector3d::Zero(), 0.0, 1e-3);
  EXPECT_NEAR(kairos::core::attitude_angle(o.q_d, Eigen::Quaterniond::Identity()), p.tilt_rate_max * 1e-3, 1e-9);
}
