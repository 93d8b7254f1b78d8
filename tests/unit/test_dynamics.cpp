// Unit tests of the rigid-body plant (sim/dynamics): paper eqs (1)-(3), (8) in
// ENU, integrated with classical RK4:
//   m xi''   = T R e_z - m g e_z + F_ext
//   q'       = 1/2 q (x) (0, omega)
//   J omega' = -omega x J omega + tau + d,   d = r_cp x (R^T F_ext) + tau_ext
// Each tolerance is justified next to it (eps = 2.2e-16).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>

#include "kairos/core/quaternion.hpp"
#include "kairos/core/state.hpp"
#include "kairos/dynamics/airframe.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using kairos::core::Command;
using kairos::core::kGravity;
using kairos::core::VehicleState;
using kairos::dynamics::AirframeParams;
using kairos::dynamics::DisturbanceParams;
using kairos::dynamics::RigidBody;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 1e-3;  // the project's default step

// Runs `steps` steps of `dt` from t = 0 (t_k = k dt, as the sim does).
void RunSteps(RigidBody& body, const Command& cmd, std::int64_t steps, double dt = kDt, std::int64_t first_step = 0) {
  for (std::int64_t k = first_step; k < first_step + steps; ++k) body.step(cmd, static_cast<double>(k) * dt, dt);
}

// ---------------------------------------------------------------------------
// Torque-free tumble (Dzhanibekov effect) with the non-diagonal inertia

class TorqueFreeTumble : public ::testing::Test {
 protected:
  void SetUp() override {
    const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(params_.inertia_kgm2);
    ASSERT_EQ(eig.info(), Eigen::Success);
    moments_ = eig.eigenvalues();   // ascending: I1 < I2 < I3
    axes_ = eig.eigenvectors();     // principal axes, body frame
  }
  AirframeParams params_;
  Vector3d moments_;
  Matrix3d axes_;
};

TEST_F(TorqueFreeTumble, DefaultInertiaIsGenuinelyNonDiagonalWithDistinctPrincipalMoments) {
  const Matrix3d& J = params_.inertia_kgm2;
  EXPECT_GT(J.cwiseAbs().minCoeff(), 0.0) << "every product of inertia is non-zero";
  EXPECT_LE((J - J.transpose()).norm(), 0.0);
  EXPECT_GT(moments_[0], 0.0);
  // Distinct principal moments: the middle axis is strictly unstable.
  EXPECT_GT(moments_[1] - moments_[0], 1e-5);
  EXPECT_GT(moments_[2] - moments_[1], 1e-5);
  // Principal axes are not the body axes (J is not diagonal in FLU).
  EXPECT_LT(axes_.cwiseAbs().colwise().maxCoeff().minCoeff(), 1.0 - 1e-6);
  // Triangle inequality of a physical body.
  EXPECT_LT(moments_[2], moments_[0] + moments_[1]);
}

TEST_F(TorqueFreeTumble, NearTheIntermediateAxisFlipsWhileConservingEnergyMomentumAndUnitNorm) {
  // |omega| = 3 rad/s mostly along the intermediate principal axis, 5 % along
  // the other two. The growth rate of the perturbation is
  //   lambda = |omega| sqrt((I2-I1)(I3-I2) / (I1 I3)) ~ 0.43 1/s
  // for this J, so the first flip comes after ~ln(1/0.05)/lambda ~ 6 s:
  // inside the 10 s window (checked below, not assumed).
  const Vector3d e_mid = axes_.col(1);
  VehicleState s0;
  s0.p_w = Vector3d(0.0, 0.0, 100.0);
  s0.v_w = Vector3d(0.3, -0.2, 0.0);
  s0.q_wb = kairos::core::quat_from_rpy(0.2, -0.1, 0.4);
  s0.omega_b = 3.0 * (e_mid + 0.05 * axes_.col(0) + 0.05 * axes_.col(2)).normalized();
  RigidBody body(params_, DisturbanceParams{}, s0);

  const double e0 = body.rotational_energy();
  const Vector3d l0 = body.angular_momentum_w();
  const double first_mid = s0.omega_b.dot(e_mid);
  double min_mid = first_mid, max_mid = first_mid;
  double max_energy_drift = 0.0, max_momentum_drift = 0.0, max_norm_error = 0.0;
  const std::int64_t steps = 10000;  // 10 s at 1 ms
  for (std::int64_t k = 0; k < steps; ++k) {
    body.step(Command{}, static_cast<double>(k) * kDt, kDt);  // zero thrust: free fall, no torque
    const VehicleState& s = body.state();
    max_energy_drift = std::max(max_energy_drift, std::fabs(body.rotational_energy() - e0) / e0);
    max_momentum_drift = std::max(max_momentum_drift, (body.angular_momentum_w() - l0).norm() / l0.norm());
    max_norm_error = std::max(max_norm_error, std::fabs(s.q_wb.norm() - 1.0));
    const double mid = s.omega_b.dot(e_mid);
    min_mid = std::min(min_mid, mid);
    max_mid = std::max(max_mid, mid);
  }
  // It really tumbles: the rate about the intermediate axis reverses (the body
  // turns over), i.e. we are not testing a trivially stable spin.
  EXPECT_GT(first_mid, 2.9);
  EXPECT_LT(min_mid, -0.9 * first_mid) << "no flip within 10 s";
  EXPECT_GE(max_mid, first_mid);

  // Tolerances of the brief. RK4's local error is O((|omega| dt)^5) ~ 2e-13 of
  // the state per step here; the invariants drift far less than that (measured
  // ~1e-14), so these bounds have margin and still catch a first-order or
  // inconsistent stage (which drifts ~1e-6).
  EXPECT_LE(max_energy_drift, 1e-12);
  EXPECT_LE(max_momentum_drift, 1e-10);
  // Renormalised after every step: |q| is 1 to an ulp or two.
  EXPECT_LE(max_norm_error, 1e-12);

  // Translation is independent of rotation with zero thrust: free fall.
  const double t = static_cast<double>(steps) * kDt;
  const Vector3d p_expected = s0.p_w + s0.v_w * t - 0.5 * kGravity * t * t * Vector3d::UnitZ();
  // ~1e4 steps of rounding on O(500) m: ~1e-10 absolute.
  EXPECT_LE((body.state().p_w - p_expected).norm(), 1e-9);
}

TEST_F(TorqueFreeTumble, IntegratorConvergesAtFourthOrder) {
  // Classical RK4: halving dt divides the global error by 2^4 = 16. Over 1 s
  // of the same tumble, compare dt = 8 ms and 4 ms against a 0.25 ms reference
  // (whose own error is 2^-10 of the 8 ms one). The ratio must be near 16; a
  // broken stage (e.g. a wrong time or a dropped k2) would give 2, 4 or 8.
  VehicleState s0;
  s0.omega_b = 3.0 * (axes_.col(1) + 0.3 * axes_.col(0) + 0.2 * axes_.col(2)).normalized();
  auto final_state = [&](double dt) {
    RigidBody b(params_, DisturbanceParams{}, s0);
    RunSteps(b, Command{}, static_cast<std::int64_t>(std::llround(1.0 / dt)), dt);
    return b.state();
  };
  const VehicleState ref = final_state(0.25e-3);
  const VehicleState coarse = final_state(8e-3), fine = final_state(4e-3);
  const double err_coarse = (coarse.omega_b - ref.omega_b).norm() + (coarse.q_wb.coeffs() - ref.q_wb.coeffs()).norm();
  const double err_fine = (fine.omega_b - ref.omega_b).norm() + (fine.q_wb.coeffs() - ref.q_wb.coeffs()).norm();
  ASSERT_GT(err_fine, 1e-13) << "errors must be above rounding for the ratio to mean anything";
  const double ratio = err_coarse / err_fine;
  EXPECT_GT(ratio, 12.0);
  EXPECT_LT(ratio, 20.0);
}

// ---------------------------------------------------------------------------
// Translation: free fall and hover against the closed form

TEST(RigidBodyTranslation, FreeFallMatchesTheClosedFormParabola) {
  // Zero thrust: xi'' = -g e_z exactly (rates do not matter). RK4 integrates a
  // constant acceleration exactly, so only rounding remains: ~3000 steps of a
  // few ulp on O(50) m values -> ~1e-11; 1e-9 as the brief asks.
  VehicleState s0;
  s0.p_w = Vector3d(1.0, -2.0, 3.0);
  s0.v_w = Vector3d(0.5, 0.25, 4.0);
  s0.q_wb = kairos::core::quat_from_rpy(0.3, 0.2, -1.0);
  s0.omega_b = Vector3d(0.4, -0.3, 1.0);
  RigidBody body(AirframeParams{}, DisturbanceParams{}, s0);
  for (int k = 0; k < 3000; ++k) {
    body.step(Command{}, k * kDt, kDt);
    const double t = (k + 1) * kDt;
    const Vector3d p = s0.p_w + s0.v_w * t - 0.5 * kGravity * t * t * Vector3d::UnitZ();
    const Vector3d v = s0.v_w - kGravity * t * Vector3d::UnitZ();
    ASSERT_LE((body.state().p_w - p).norm(), 1e-9) << "t = " << t;
    ASSERT_LE((body.state().v_w - v).norm(), 1e-9) << "t = " << t;
  }
}

TEST(RigidBodyTranslation, LevelHoverAtWeightThrustStaysExactlyPut) {
  // m = 0.5 kg: m g / m == g exactly in binary, R = I, so the net acceleration
  // is exactly 0 and nothing may move, not even by an ulp.
  AirframeParams params;
  params.mass_kg = 0.5;
  VehicleState s0;
  s0.p_w = Vector3d(1.0, 1.0, 1.0);
  RigidBody body(params, DisturbanceParams{}, s0);
  Command hover;
  hover.thrust_n = params.mass_kg * kGravity;
  RunSteps(body, hover, 5000);
  EXPECT_EQ(body.state().p_w, s0.p_w);
  EXPECT_EQ(body.state().v_w, Vector3d::Zero());
  EXPECT_EQ(body.state().omega_b, Vector3d::Zero());
  EXPECT_EQ(body.state().q_wb.coeffs(), Quaterniond::Identity().coeffs());
}

TEST(RigidBodyTranslation, LevelHoverOfAnyMassMatchesTheClosedForm) {
  // With m = 0.65 kg, (m g)/m may differ from g by 1 ulp (2e-15 m/s^2):
  // over 3 s that is < 1e-14 m. Closed form: stays put, to 1e-9.
  AirframeParams params;
  params.mass_kg = 0.65;
  VehicleState s0;
  s0.p_w = Vector3d(-3.0, 2.0, 1.5);
  RigidBody body(params, DisturbanceParams{}, s0);
  Command hover;
  hover.thrust_n = params.mass_kg * kGravity;
  RunSteps(body, hover, 3000);
  EXPECT_LE((body.state().p_w - s0.p_w).norm(), 1e-9);
  EXPECT_LE(body.state().v_w.norm(), 1e-9);
}

TEST(RigidBodyTranslation, TiltedWeightThrustAcceleratesAlongBodyZInTheWorld) {
  // Roll phi about x: R e_z = (0, -sin phi, cos phi). With T = m g and no
  // rotation, a = g (R e_z - e_z) is constant: p = p0 + a t^2 / 2. Using R^T
  // instead of R would flip the sign of a_y. Tolerance as for free fall.
  const double phi = 0.2;
  AirframeParams params;
  VehicleState s0;
  s0.q_wb = Quaterniond(Eigen::AngleAxisd(phi, Vector3d::UnitX()));
  RigidBody body(params, DisturbanceParams{}, s0);
  Command cmd;
  cmd.thrust_n = params.mass_kg * kGravity;
  RunSteps(body, cmd, 2000);
  const double t = 2.0;
  const Vector3d a = kGravity * (Vector3d(0.0, -std::sin(phi), std::cos(phi)) - Vector3d::UnitZ());
  EXPECT_LE((body.state().p_w - 0.5 * a * t * t).norm(), 1e-9);
  EXPECT_LE((body.state().v_w - a * t).norm(), 1e-9);
  // omega = 0, no torque: the attitude does not move at all.
  EXPECT_EQ(body.state().q_wb.coeffs(), s0.q_wb.normalized().coeffs());
}

// ---------------------------------------------------------------------------
// Disturbance: force at the centre of pressure, pure torque, start time

// Rate derivative at t = 0 from one tiny step h starting at rest. With
// omega(0) = 0 and a constant world force, omega''(0) = J^-1 (r x (d/dt R^T) F
// - ...) = 0 because every term carries a factor omega(0) = 0, so
// omega(h)/h = omega'(0) + h^2 omega'''/6. Here |omega'| ~ 10 rad/s^2 and
// |omega'''| <~ 1e3 rad/s^4, so with h = 1e-6 the error is ~1e-10 absolute
// (~1e-11 relative); rounding of omega(h) ~ 1e-5 adds eps-level. Callers
// use 1e-8 relative.
Vector3d RateDerivativeFromRest(const AirframeParams& params, const DisturbanceParams& dist,
                                const Quaterniond& q, const Command& cmd = Command{}) {
  VehicleState s0;
  s0.q_wb = q;
  RigidBody body(params, dist, s0);
  const double h = 1e-6;
  body.step(cmd, 0.0, h);
  return body.state().omega_b / h;
}

TEST(Disturbance, MomentOfTheForceAboutTheCentreOfPressureDrivesTheRates) {
  // Hand case: yaw +90 deg (body x points north), F_ext = 1 N east.
  // In the body frame east is -y: R^T F = (0, -1, 0) N.
  // r_cp = (0.01, -0.005, 0.03) m, so
  //   d = r x (0,-1,0) = (r_y*0 - r_z*(-1), r_z*0 - r_x*0, r_x*(-1) - r_y*0)
  //     = (0.03, 0, -0.01) N m.
  // (With R instead of R^T the body force would be (0, +1, 0) and d flips sign.)
  AirframeParams params;
  ASSERT_EQ(params.cop_offset_b_m, Vector3d(0.01, -0.005, 0.03));
  DisturbanceParams dist;
  dist.start_s = 0.0;
  dist.force_w_n = Vector3d(1.0, 0.0, 0.0);
  const Quaterniond yaw90(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()));
  const Vector3d wdot = RateDerivativeFromRest(params, dist, yaw90);
  const Vector3d moment = params.inertia_kgm2 * wdot;  // J omega' = d at omega = 0
  EXPECT_LE((moment - Vector3d(0.03, 0.0, -0.01)).norm(), 1e-8 * 0.03);
  // The non-diagonal J couples it into all three rates: omega' = J^-1 d.
  const Vector3d expected = params.inertia_kgm2.inverse() * Vector3d(0.03, 0.0, -0.01);
  EXPECT_LE((wdot - expected).norm(), 1e-8 * expected.norm());
  EXPECT_GT(std::fabs(wdot.y()), 1e-3) << "coupling through the products of inertia";
}

TEST(Disturbance, ForceMomentUsesTheBodyFrameForceAtAGenericAttitudePlusThePureTorque) {
  AirframeParams params;
  DisturbanceParams dist;
  dist.start_s = 0.0;
  dist.force_w_n = Vector3d(0.8, -1.5, 2.0);
  dist.torque_b_nm = Vector3d(0.002, -0.001, 0.003);
  const Quaterniond q = kairos::core::quat_from_rpy(0.4, -0.3, 1.1);
  const Matrix3d R = q.toRotationMatrix();
  const Vector3d d = params.cop_offset_b_m.cross(R.transpose() * dist.force_w_n) + dist.torque_b_nm;
  const Vector3d expected = params.inertia_kgm2.inverse() * d;
  const Vector3d wdot = RateDerivativeFromRest(params, dist, q);
  EXPECT_LE((wdot - expected).norm(), 1e-8 * expected.norm());
  // And a control torque simply adds to it (tau + d).
  Command cmd;
  cmd.torque_b = Vector3d(-0.01, 0.02, 0.005);
  const Vector3d wdot_tau = RateDerivativeFromRest(params, dist, q, cmd);
  const Vector3d expected_tau = params.inertia_kgm2.inverse() * (d + cmd.torque_b);
  EXPECT_LE((wdot_tau - expected_tau).norm(), 1e-8 * expected_tau.norm());
}

TEST(Disturbance, ForceAppearsInTheAccelerationDividedByMass) {
  // Zero thrust, constant F: xi'' = F/m - g e_z, constant, so RK4 is exact and
  // v(h)/h equals it to rounding (a few ulp of 10 m/s^2): 1e-12 relative.
  AirframeParams params;
  params.mass_kg = 0.5;
  DisturbanceParams dist;
  dist.start_s = 0.0;
  dist.force_w_n = Vector3d(1.0, -0.5, 0.25);
  VehicleState s0;
  s0.q_wb = kairos::core::quat_from_rpy(0.4, -0.3, 1.1);  // the force is world-frame: attitude irrelevant
  RigidBody body(params, dist, s0);
  body.step(Command{}, 0.0, kDt);
  const Vector3d accel = body.state().v_w / kDt;
  const Vector3d expected(2.0, -1.0, 0.5 - kGravity);
  EXPECT_LE((accel - expected).norm(), 1e-12 * expected.norm());
}

TEST(Disturbance, HasNoEffectWhatsoeverBeforeItsStartTime) {
  // Every RK4 stage of the first 499 steps is at t <= 0.499 s < start = 0.5 s:
  // the disturbed run must be bit-identical to an undisturbed one.
  AirframeParams params;
  DisturbanceParams dist;
  dist.start_s = 0.5;
  dist.force_w_n = Vector3d(3.0, -2.0, 1.0);
  dist.force_amplitude_w_n = Vector3d(1.0, 1.0, 1.0);
  dist.torque_b_nm = Vector3d(0.01, 0.02, -0.01);
  dist.frequency_hz = 2.0;
  VehicleState s0;
  s0.omega_b = Vector3d(0.3, -0.2, 0.5);
  s0.q_wb = kairos::core::quat_from_rpy(0.1, 0.2, 0.3);
  RigidBody disturbed(params, dist, s0), clean(params, DisturbanceParams{}, s0);
  Command cmd;
  cmd.thrust_n = 4.0;
  RunSteps(disturbed, cmd, 499);
  RunSteps(clean, cmd, 499);
  EXPECT_EQ(disturbed.state().p_w, clean.state().p_w);
  EXPECT_EQ(disturbed.state().v_w, clean.state().v_w);
  EXPECT_EQ(disturbed.state().q_wb.coeffs(), clean.state().q_wb.coeffs());
  EXPECT_EQ(disturbed.state().omega_b, clean.state().omega_b);
  // After the start it does act: 0.1 s of >= 2 N on 0.5 kg is >= 0.4 m/s.
  RunSteps(disturbed, cmd, 101, kDt, 499);
  RunSteps(clean, cmd, 101, kDt, 499);
  EXPECT_GT((disturbed.state().v_w - clean.state().v_w).norm(), 0.3);
  EXPECT_GT((disturbed.state().omega_b - clean.state().omega_b).norm(), 0.1);
}

TEST(Disturbance, SinusoidalForceIsEvaluatedAtTheStageTimes) {
  // Zero thrust and a force that depends on time only: v' = g + F(t)/m, so
  // RK4 reduces to Simpson's rule on F, with error dt^5 |F^(4)| / 2880 per
  // step (~1e-15 here: A/m = 2 m/s^2, 2 pi f = 6.3 1/s). Closed form:
  //   v_y(t) = (A/m) (1 - cos(2 pi f t)) / (2 pi f).
  // Over 1 s the rounding of 1000 steps (~1e-13) dominates: 1e-10. Evaluating
  // any stage at the wrong time (e.g. k4 at t) is an O(dt) error ~1e-3.
  AirframeParams params;
  params.mass_kg = 0.5;
  DisturbanceParams dist;
  dist.start_s = 0.0;
  dist.force_amplitude_w_n = Vector3d(0.0, 1.0, 0.0);
  dist.frequency_hz = 1.0;
  RigidBody body(params, dist, VehicleState{});
  const double w = 2.0 * kPi * dist.frequency_hz;
  for (int k = 0; k < 1000; ++k) {
    body.step(Command{}, k * kDt, kDt);
    const double t = (k + 1) * kDt;
    ASSERT_NEAR(body.state().v_w.y(), (1.0 / 0.5) * (1.0 - std::cos(w * t)) / w, 1e-10) << "t = " << t;
  }
}

TEST(Disturbance, DefaultNeverStarts) {
  const DisturbanceParams dist;
  EXPECT_EQ(dist.force_w(1e9), Vector3d::Zero());
  EXPECT_EQ(dist.torque_b(1e9), Vector3d::Zero());
}

TEST(Disturbance, GustIsASinusoidInTheForceAndACosinusoidInTheTorqueFromTheStart) {
  DisturbanceParams dist;
  dist.start_s = 1.0;
  dist.force_w_n = Vector3d(1.0, 0.0, 0.0);
  dist.force_amplitude_w_n = Vector3d(0.0, 2.0, 0.0);
  dist.torque_b_nm = Vector3d(0.0, 0.0, 0.1);
  dist.torque_amplitude_b_nm = Vector3d(0.05, 0.0, 0.0);
  dist.frequency_hz = 2.0;
  // Quarter period after the start (0.125 s at 2 Hz): sin = 1, cos = 0.
  // sin/cos of pi/2 within 1 ulp -> 1e-15 absolute.
  EXPECT_LE((dist.force_w(1.125) - Vector3d(1.0, 2.0, 0.0)).norm(), 1e-15);
  EXPECT_LE((dist.torque_b(1.125) - Vector3d(0.0, 0.0, 0.1)).norm(), 1e-15);
  // At the start: sin = 0, cos = 1.
  EXPECT_EQ(dist.force_w(1.0), Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(dist.torque_b(1.0), Vector3d(0.05, 0.0, 0.1));
  // Just before: nothing.
  EXPECT_EQ(dist.force_w(0.999999), Vector3d::Zero());
  EXPECT_EQ(dist.torque_b(0.999999), Vector3d::Zero());
}

// ---------------------------------------------------------------------------
// Diagnostics

TEST(RigidBodyDiagnostics, EnergyAndWorldMomentumMatchHandValues) {
  AirframeParams params;
  VehicleState s0;
  s0.q_wb = Quaterniond(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()));
  s0.omega_b = Vector3d(2.0, 0.0, 0.0);
  const RigidBody body(params, DisturbanceParams{}, s0);
  const Matrix3d& J = params.inertia_kgm2;
  // E = 1/2 w^T J w = 1/2 * 4 * Jxx; exact up to an ulp.
  EXPECT_NEAR(body.rotational_energy(), 2.0 * J(0, 0), 1e-15);
  // L_b = J w = 2 * (Jxx, Jyx, Jzx); yaw 90 deg maps body (a, b, c) to world (-b, a, c).
  const Vector3d lb = 2.0 * J.col(0);
  EXPECT_LE((body.angular_momentum_w() - Vector3d(-lb.y(), lb.x(), lb.z())).norm(), 1e-17);
}

TEST(RigidBodyDiagnostics, QuaternionIsRenormalisedAfterEveryStepEvenWithCoarseSteps) {
  // |omega| dt = 1 rad per step: the raw RK4 update of q' = 1/2 Omega q
  // leaves |q| off by ~1e-3 (the series of exp is cut at 4th order); the plant
  // must project back to the unit sphere (to ~2 ulp).
  VehicleState s0;
  s0.omega_b = Vector3d(6.0, -8.0, 0.0);  // |omega| = 10 rad/s
  RigidBody body(AirframeParams{}, DisturbanceParams{}, s0);
  for (int k = 0; k < 20; ++k) {
    body.step(Command{}, k * 0.1, 0.1);
    ASSERT_NEAR(body.state().q_wb.norm(), 1.0, 1e-15) << "step " << k;
  }
}

TEST(RigidBodyDiagnostics, InitialQuaternionIsNormalised) {
  VehicleState s0;
  s0.q_wb = Quaterniond(2.0, 0.0, 0.0, 0.0);
  const RigidBody body(AirframeParams{}, DisturbanceParams{}, s0);
  EXPECT_EQ(body.state().q_wb.coeffs(), Quaterniond::Identity().coeffs());
}

// ---------------------------------------------------------------------------
// Actuator model: limits and motor lag

TEST(Actuators, AreOffByDefaultSoTheCommandPassesThroughExactly) {
  const AirframeParams params;
  EXPECT_FALSE(params.limits_enabled);
  EXPECT_EQ(params.motor_time_constant_s, 0.0);
  RigidBody body(params, DisturbanceParams{}, VehicleState{});
  Command wild;
  wild.thrust_n = 1234.5;  // far beyond the (disabled) 20 N limit
  wild.torque_b = Vector3d(50.0, -70.0, 0.123456789);
  body.step(wild, 0.0, kDt);
  EXPECT_EQ(body.applied().thrust_n, wild.thrust_n);
  EXPECT_EQ(body.applied().torque_b, wild.torque_b);
  Command negative;
  negative.thrust_n = -3.0;
  body.step(negative, kDt, kDt);
  EXPECT_EQ(body.applied().thrust_n, -3.0);
  EXPECT_EQ(body.counters().thrust_saturated_steps, 0u);
  EXPECT_EQ(body.counters().torque_saturated_steps, 0u);
}

TEST(Actuators, WhenLimitedClampThrustAndEachTorqueAxisAndCountSaturatedSteps) {
  AirframeParams params;
  params.limits_enabled = true;
  params.thrust_min_n = 0.5;
  params.thrust_max_n = 12.0;
  params.torque_max_nm = 0.1;
  RigidBody body(params, DisturbanceParams{}, VehicleState{});

  Command inside;
  inside.thrust_n = 5.0;
  inside.torque_b = Vector3d(0.05, -0.1, 0.0);  // exactly at the bound is not saturated
  body.step(inside, 0.0, kDt);
  EXPECT_EQ(body.applied().thrust_n, 5.0);
  EXPECT_EQ(body.applied().torque_b, inside.torque_b);
  EXPECT_EQ(body.counters().thrust_saturated_steps, 0u);
  EXPECT_EQ(body.counters().torque_saturated_steps, 0u);

  Command high;
  high.thrust_n = 30.0;
  high.torque_b = Vector3d(0.5, -0.2, 0.01);
  body.step(high, kDt, kDt);
  EXPECT_EQ(body.applied().thrust_n, 12.0);
  EXPECT_EQ(body.applied().torque_b, Vector3d(0.1, -0.1, 0.01));
  EXPECT_EQ(body.counters().thrust_saturated_steps, 1u);
  EXPECT_EQ(body.counters().torque_saturated_steps, 1u) << "one count per step, not per axis";

  Command low;
  low.thrust_n = -2.0;
  body.step(low, 2 * kDt, kDt);
  EXPECT_EQ(body.applied().thrust_n, 0.5);
  EXPECT_EQ(body.counters().thrust_saturated_steps, 2u);
  EXPECT_EQ(body.counters().torque_saturated_steps, 1u);
}

TEST(Actuators, ClampedThrustIsWhatTheDynamicsSee) {
  // From rest, level: v_z(h) = (T_applied/m - g) h exactly (constant accel).
  AirframeParams params;
  params.limits_enabled = true;
  params.thrust_max_n = 8.0;
  params.mass_kg = 0.5;
  RigidBody body(params, DisturbanceParams{}, VehicleState{});
  Command cmd;
  cmd.thrust_n = 100.0;
  body.step(cmd, 0.0, kDt);
  EXPECT_NEAR(body.state().v_w.z(), (8.0 / 0.5 - kGravity) * kDt, 1e-15);
}

TEST(Actuators, MotorLagFollowsTheFirstOrderStepResponse) {
  // tau_m = 20 ms, dt = 1 ms, step input from rest: y(t_k) = u (1 - e^{-t_k/tau})
  // exactly at the samples (exact ZOH discretisation). The recursion adds
  // ~1 ulp per step: 200 steps on values <= 6 -> < 1e-12 absolute.
  AirframeParams params;
  params.motor_time_constant_s = 0.02;
  RigidBody body(params, DisturbanceParams{}, VehicleState{});
  Command cmd;
  cmd.thrust_n = 6.0;
  cmd.torque_b = Vector3d(0.01, -0.02, 0.03);
  for (int k = 1; k <= 200; ++k) {
    body.step(cmd, (k - 1) * kDt, kDt);
    const double frac = 1.0 - std::exp(-k * kDt / params.motor_time_constant_s);
    ASSERT_NEAR(body.applied().thrust_n, 6.0 * frac, 1e-12) << "k = " << k;
    ASSERT_LE((body.applied().torque_b - cmd.torque_b * frac).norm(), 1e-15) << "k = " << k;
  }
  // After one time constant: 1 - 1/e = 63.2 %.
  RigidBody b2(params, DisturbanceParams{}, VehicleState{});
  RunSteps(b2, cmd, 20);
  EXPECT_NEAR(b2.applied().thrust_n / 6.0, 1.0 - std::exp(-1.0), 1e-12);
  // And it decays back the same way when the command drops to zero.
  const double from = b2.applied().thrust_n;
  RunSteps(b2, Command{}, 20, kDt, 20);
  EXPECT_NEAR(b2.applied().thrust_n, from * std::exp(-1.0), 1e-12);
}

TEST(Actuators, LagAfterClampNeverExceedsTheLimits) {
  AirframeParams params;
  params.limits_enabled = true;
  params.thrust_max_n = 10.0;
  params.torque_max_nm = 0.05;
  params.motor_time_constant_s = 0.01;
  RigidBody body(params, DisturbanceParams{}, VehicleState{});
  Command cmd;
  cmd.thrust_n = 50.0;
  cmd.torque_b = Vector3d(1.0, -1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    body.step(cmd, k * kDt, kDt);
    ASSERT_LE(body.applied().thrust_n, 10.0);
    ASSERT_LE(body.applied().torque_b.cwiseAbs().maxCoeff(), 0.05);
  }
  // 500 ms = 50 time constants: converged to the clamped value to ~e^-50.
  EXPECT_NEAR(body.applied().thrust_n, 10.0, 1e-12);
  EXPECT_EQ(body.counters().thrust_saturated_steps, 500u);
  EXPECT_EQ(body.counters().torque_saturated_steps, 500u);
}

}  // namespace
