// Lee SE(3) geometric controller (agent/control/lee.hpp) on the RigidBody
// plant, and the minimum-jerk transition it flies (plan::Transition).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kairos/control/lee.hpp"
#include "kairos/control/vehicle_controller.hpp"
#include "kairos/dynamics/airframe.hpp"
#include "kairos/plan/trajectory.hpp"

namespace {
using namespace kairos;

Eigen::Matrix3d random_rotation(std::mt19937& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(g), n(g), n(g), n(g)).normalized().toRotationMatrix();
}

control::Reference hold(const Eigen::Vector3d& p) {
  control::Reference r;
  r.p_w = p;
  return r;
}

// Flies the plant for t_end seconds on a fixed reference; returns the final
// true state (no sensor noise, no disturbance).
core::VehicleState fly(control::LeeController& c, const dynamics::AirframeParams& air, core::VehicleState x0,
                       const control::Reference& ref, double t_end, double* max_err_after = nullptr,
                       double after_s = 0.0) {
  const double dt = 1e-3;
  dynamics::RigidBody body(air, dynamics::DisturbanceParams{}, x0);
  const auto n = static_cast<std::size_t>(std::llround(t_end / dt));
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (max_err_after && t >= after_s) *max_err_after = std::max(*max_err_after, (body.state().p_w - ref.p_w).norm());
    body.step(c.update(t, dt, body.state(), ref), t, dt);
  }
  return body.state();
}

TEST(LeeAttitudeError, ZeroAtTheDesiredAttitudeAndPositiveElsewhere) {
  std::mt19937 g(3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Matrix3d rd = random_rotation(g);
    const control::AttitudeError same = control::lee_attitude_error(rd, rd);
    // Zero up to the rounding of R_d^T R (a few ulps per entry).
    EXPECT_LT(same.e_r.norm(), 1e-14);
    EXPECT_NEAR(same.psi, 0.0, 1e-14);
    // A rotation by angle a about any axis: Psi = 1 - cos a, |e_R| = sin a.
    const double a = 0.1 + 0.05 * i;
    const Eigen::Vector3d axis = random_rotation(g).col(0);
    const Eigen::Matrix3d r = rd * Eigen::AngleAxisd(a, axis).toRotationMatrix();
    const control::AttitudeError e = control::lee_attitude_error(rd, r);
    EXPECT_NEAR(e.psi, 1.0 - std::cos(a), 1e-12);
    EXPECT_NEAR(e.e_r.norm(), std::fabs(std::sin(a)), 1e-12);
    // e_R points along the error axis (body frame of R_d): sin a * axis.
    EXPECT_LT((e.e_r - std::sin(a) * axis).norm(), 1e-12);
  }
}

TEST(Lee, HoverEquilibriumHoldsWhenTheBeliefIsTheAirframe) {
  const dynamics::AirframeParams air;  // the default belief is this airframe
  control::LeeController c;
  core::VehicleState x0;
  x0.p_w = Eigen::Vector3d(1.0, -2.0, 1.5);
  // At the equilibrium: thrust m g, no torque.
  const core::Command cmd = c.update(0.0, 1e-3, x0, hold(x0.p_w));
  EXPECT_NEAR(cmd.thrust_n, air.mass_kg * core::kGravity, 1e-12);
  EXPECT_LT(cmd.torque_b.norm(), 1e-15);
  control::LeeController c2;
  double max_err = 0.0;
  const core::VehicleState x = fly(c2, air, x0, hold(x0.p_w), 5.0, &max_err);
  EXPECT_LT(max_err, 1e-9);
  EXPECT_LT(x.v_w.norm(), 1e-9);
  EXPECT_LT(x.omega_b.norm(), 1e-9);
}

TEST(Lee, StepResponseConvergesWithTheIntegralDespiteA30PercentMassError) {
  dynamics::AirframeParams air;
  air.mass_kg = 0.65;  // the belief stays 0.5 kg
  core::VehicleState x0;
  x0.p_w = Eigen::Vector3d(0.02, -0.02, 0.02);  // k_x |e_x| = 3 N per axis: inside the envelope
  const Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  control::LeeController with_i;
  double late_err = 0.0;
  const core::VehicleState x = fly(with_i, air, x0, hold(goal), 6.0, &late_err, 4.0);
  // Triple pole near -10 rad/s: the 35 mm step and the 1.5 N weight error
  // are gone to well under 1 mm after 4 s.
  EXPECT_LT(late_err, 1e-3);
  EXPECT_LT((x.p_w - goal).norm(), 1e-4);
  // Without the integral the paper's controller keeps a steady offset of
  // (m - m_belief) g / k_x = 1.47 N / 150 N/m = 9.8 mm below the goal.
  control::LeeParams p;
  p.ki.setZero();
  control::LeeController no_i(p);
  const core::VehicleState y = fly(no_i, air, x0, hold(goal), 6.0);
  EXPECT_NEAR(y.p_w.z(), -(air.mass_kg - p.mass_kg) * core::kGravity / p.kx.z(), 1e-4);
}

TEST(Lee, LargeErrorsStayInsideTheSafetyEnvelopeAndTheIntegralDoesNotWindUp) {
  control::LeeParams p;
  p.thrust_max_n = 12.0;
  p.torque_max_nm = Eigen::Vector3d(0.5, 0.6, 0.7);
  control::LeeController c(p);
  core::VehicleState x;
  x.p_w = Eigen::Vector3d(0.0, 0.0, -100.0);  // 100 m below: F_d far above the envelope
  x.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, 1, 0).normalized()));
  x.omega_b = Eigen::Vector3d(30.0, -30.0, 20.0);
  core::Command cmd;
  for (int k = 0; k < 1000; ++k) {
    cmd = c.update(k * 1e-3, 1e-3, x, hold(Eigen::Vector3d::Zero()));
    ASSERT_LE(cmd.thrust_n, p.thrust_max_n);
    ASSERT_GE(cmd.thrust_n, 0.0);
    for (int i = 0; i < 3; ++i) ASSERT_LE(std::fabs(cmd.torque_b[i]), p.torque_max_nm[i]);
  }
  EXPECT_TRUE(c.state().torque_saturated);
  // Tilted 143 deg from the desired (upright) thrust axis: F_d . R e3 < 0,
  // so the thrust is 0 (clamped) and the integral is frozen.
  EXPECT_EQ(cmd.thrust_n, 0.0);
  EXPECT_TRUE(c.state().thrust_saturated);
  EXPECT_LT(c.state().e_i.norm(), 1e-12);

  // Upright far below: thrust clamped at the top, integral still frozen.
  x.q_wb.setIdentity();
  x.omega_b.setZero();
  control::LeeController up(p);
  for (int k = 0; k < 100; ++k) cmd = up.update(k * 1e-3, 1e-3, x, hold(Eigen::Vector3d::Zero()));
  EXPECT_EQ(cmd.thrust_n, p.thrust_max_n);
  EXPECT_LT(up.state().e_i.norm(), 1e-12);

  // An unsaturated error integrates, clamped at integral_max_ms.
  x.p_w = Eigen::Vector3d(0.02, 0.0, 0.0);
  control::LeeController small(p);
  for (int k = 0; k < 2000; ++k) small.update(k * 1e-3, 1e-3, x, hold(Eigen::Vector3d::Zero()));
  EXPECT_FALSE(small.state().thrust_saturated);
  EXPECT_DOUBLE_EQ(small.state().e_i.x(), p.integral_max_ms);
}

TEST(VehicleController, TypeNamesRoundTripAndUnknownIsRejected) {
  for (auto t : {control::ControllerType::kSmcTbg, control::ControllerType::kLee})
    EXPECT_EQ(control::parse_controller_type(control::to_string(t)), t);
  EXPECT_FALSE(control::parse_controller_type("pid").has_value());
  EXPECT_FALSE(control::parse_controller_type("LEE").has_value());
  control::ControllerConfig cfg;
  cfg.type = control::ControllerType::kLee;
  const control::VehicleController v(cfg);
  EXPECT_NE(v.lee(), nullptr);
  EXPECT_EQ(v.smc(), nullptr);
}

// plan::Transition: starts at the given state and joins the orbit at t1 with
// equal position, velocity and acceleration; v, a, j are the derivatives of p.
TEST(Transition, StartsAtTheGivenStateJoinsTheOrbitAndIsDifferentiated) {
  plan::OrbitSpec circle;
  circle.center_w = Eigen::Vector3d(1.0, 1.0, 1.0);
  circle.radius_m = 0.5;
  circle.rate_radps = 1.0;
  circle.phase0_rad = 0.3;
  circle.t_ref_s = 5.0;
  plan::RefSample from;
  from.p_w = Eigen::Vector3d(0.75, 1.0, 1.0);
  from.v_w = Eigen::Vector3d(0.1, -0.2, 0.05);
  from.a_w = Eigen::Vector3d(-0.3, 0.0, 0.2);
  const plan::Transition tr = plan::transition_onto(circle, 5.0, 8.0, from);
  const plan::RefSample s0 = plan::sample(circle, tr, 5.0);
  EXPECT_LT((s0.p_w - from.p_w).norm(), 1e-12);
  EXPECT_LT((s0.v_w - from.v_w).norm(), 1e-12);
  EXPECT_LT((s0.a_w - from.a_w).norm(), 1e-12);
  const double t1 = 8.0 - 1e-9;
  const plan::RefSample end = plan::sample(circle, tr, t1), orbit = plan::sample(circle, t1);
  EXPECT_LT((end.p_w - orbit.p_w).norm(), 1e-9);
  EXPECT_LT((end.v_w - orbit.v_w).norm(), 1e-7);
  EXPECT_LT((end.a_w - orbit.a_w).norm(), 1e-6);
  const plan::RefSample after = plan::sample(circle, tr, 9.0);
  EXPECT_EQ(after.p_w, plan::sample(circle, 9.0).p_w);
  // Central differences: v = p', a = v', j = a' (O(h^2) = 1e-8 with h = 1e-4).
  const double h = 1e-4;
  for (double t : {5.5, 6.7, 7.9}) {
    const plan::RefSample m = plan::sample(circle, tr, t - h), c = plan::sample(circle, tr, t), p = plan::sample(circle, tr, t + h);
    EXPECT_LT(((p.p_w - m.p_w) / (2 * h) - c.v_w).norm(), 1e-6);
    EXPECT_LT(((p.v_w - m.v_w) / (2 * h) - c.a_w).norm(), 1e-6);
    EXPECT_LT(((p.a_w - m.a_w) / (2 * h) - c.j_w).norm(), 1e-6);
  }
}

TEST(OrbitJerk, IsTheDerivativeOfTheAccelerationOnHelixAndRampedLoops) {
  plan::OrbitSpec helix;
  helix.radius_m = 0.5;
  helix.radius_rate_mps = 0.1;
  helix.rate_radps = 2.0;
  helix.climb_mps = 0.3;
  plan::OrbitSpec loop;
  loop.axis_a_w = -Eigen::Vector3d::UnitZ();
  loop.radius_m = 1.0;
  loop.rate_radps = 4.2;
  loop.turns = 2.0;
  loop.ramp_s = 1.0;
  const double h = 1e-4;
  for (const plan::OrbitSpec& o : {helix, loop}) {
    for (double t : {0.3, 0.77, 1.5, 2.9, 3.2}) {
      const plan::RefSample m = plan::sample(o, t - h), p = plan::sample(o, t + h), c = plan::sample(o, t);
      EXPECT_LT(((p.a_w - m.a_w) / (2 * h) - c.j_w).norm(), 1e-5 * (1.0 + c.j_w.norm())) << "t = " << t;
    }
  }
}

}  // namespace
