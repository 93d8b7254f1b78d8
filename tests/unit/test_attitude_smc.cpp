// Attitude SMC (eqs (4)-(23)) with its TBG, on the real RigidBody plant
// (non-diagonal J), from every ordered pair of 8 attitudes.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "kairos/control/attitude_smc.hpp"
#include "kairos/control/controller.hpp"
#include "kairos/core/quaternion.hpp"
#include "kairos/dynamics/airframe.hpp"

namespace {

using kairos::core::quat_from_rpy;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::array<Eigen::Quaterniond, 8> attitudes() {
  return {
      Eigen::Quaterniond::Identity(),
      quat_from_rpy(0.0, 0.0, 175.0 * kDeg),  // 175 deg yaw
      quat_from_rpy(170.0 * kDeg, 0.0, 0.0),  // 170 deg roll
      quat_from_rpy(kPi, 0.0, 0.0),           // inverted
      quat_from_rpy(0.0, 90.0 * kDeg, 0.0),   // nose up
      quat_from_rpy(0.3, -0.5, 2.0),
      quat_from_rpy(2.5, 1.0, -2.0),          // nearly inverted, arbitrary yaw
      quat_from_rpy(0.0, 1.2, -2.1),
  };
}

struct Outcome {
  double angle_at_tb = 0.0;   // [rad] at the end of the attitude TBG window
  double angle_final = 0.0;   // [rad]
  double rate_final = 0.0;    // [rad/s]
  double max_torque = 0.0;    // [N m]
};

// Regulate from q0 to the constant goal, feeding the controller -q (the other
// half of the double cover) at every step. Thrust 0: the attitude alone.
Outcome fly(const kairos::control::AttitudeSmcParams& params, const Eigen::Quaterniond& q0,
            const Eigen::Quaterniond& goal, double t_end) {
  kairos::dynamics::AirframeParams air;  // non-diagonal J
  kairos::core::VehicleState x0;
  x0.q_wb = q0;
  kairos::dynamics::RigidBody body(air, {}, x0);
  kairos::control::AttitudeSmc smc(params);
  Outcome out;
  const double dt = 1e-3;
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const kairos::core::VehicleState& x = body.state();
    if (k == static_cast<int>(std::lround(params.tbg_s / dt))) out.angle_at_tb = kairos::core::attitude_angle(x.q_wb, goal);
    const Eigen::Quaterniond q_meas(-x.q_wb.coeffs());  // double cover: -q every step
    kairos::core::Command cmd;
    cmd.torque_b = smc.update(q_meas, x.omega_b, goal, Eigen::Vector3d::Zero(), t, dt);
    out.max_torque = std::max(out.max_torque, cmd.torque_b.cwiseAbs().maxCoeff());
    body.step(cmd, t, dt);
  }
  out.angle_final = kairos::core::attitude_angle(body.state().q_wb, goal);
  out.rate_final = body.state().omega_b.norm();
  return out;
}

}  // namespace

TEST(AttitudeSmc, ConvergesFromEveryPairOfEightAttitudesWhileFedTheNegatedQuaternion) {
  const auto att = attitudes();
  for (const auto& gains : {kairos::control::catch_gains().attitude, kairos::control::aggressive_gains().attitude}) {
    double worst_tb = 0.0, worst_final = 0.0;
    for (std::size_t i = 0; i < att.size(); ++i) {
      for (std::size_t j = 0; j < att.size(); ++j) {
        if (i == j) continue;
        const double e0 = kairos::core::attitude_angle(att[i], att[j]);
        const Outcome o = fly(gains, att[i], att[j], gains.tbg_s + 1.5);
        // 1.5 s after the window: at the practical zero of a 16-bit attitude
        // estimate (~1e-4 rad), far below any visible error; rates settled.
        EXPECT_LT(o.angle_final, 1e-4) << "pair " << i << "->" << j << " e0 " << e0 / kDeg << " deg";
        EXPECT_LT(o.rate_final, 1e-3) << "pair " << i << "->" << j;
        worst_tb = std::max(worst_tb, o.angle_at_tb);
        worst_final = std::max(worst_final, o.angle_final);
      }
    }
    // At t_b the TBG has removed the bulk of the error even from 180 deg
    // (q0e is clamped, so the closed-form ratio delta^(1+eps) is not reached
    // from huge errors; measured worst 0.32 deg, bound 1 deg).
    EXPECT_LT(worst_tb, 1.0 * kDeg);
    std::printf("[ figures  ] window %.2f s: worst angle at t_b %.3g deg, worst final %.3g rad\n", gains.tbg_s,
                worst_tb / kDeg, worst_final);
  }
}

TEST(AttitudeSmc, ReachesTheGoalBeforeTheTbgWindowEndsFromModerateErrors) {
  // Errors below ~100 deg keep q0e above the clamp, so the TBG's closed form
  // applies: q_e(t_b) = q_e(t0) (delta / (1 + delta))^(1 + eps) ~ 5e-4 q_e(t0).
  // The loop tracks the TBG surface, not exactly (finite gains, S_d term):
  // allow 1e-2 of the initial angle.
  auto gains = kairos::control::catch_gains().attitude;
  const Eigen::Quaterniond goal = quat_from_rpy(0.1, -0.2, 0.5);
  for (const Eigen::Quaterniond& q0 : {quat_from_rpy(0.5, 0.3, -0.4), quat_from_rpy(-0.6, 0.0, 1.2),
                                       quat_from_rpy(0.0, 0.0, 2.0)}) {
    const double e0 = kairos::core::attitude_angle(q0, goal);
    const Outcome o = fly(gains, q0, goal, gains.tbg_s + 0.01);
    EXPECT_LT(o.angle_at_tb, 1e-2 * e0) << "e0 " << e0 / kDeg << " deg";
  }
}

TEST(AttitudeSmc, LiteralWorldFrameErrorOfEq10FailsFromLargeErrors) {
  // Documentation of the departure from (10)-(11): the same gains with the
  // literal error q (x) q_d*, w_e = w - w_d do not converge from every pair.
  auto gains = kairos::control::catch_gains().attitude;
  gains.literal_world_frame_error = true;
  const auto att = attitudes();
  int failures = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < att.size(); ++i) {
    for (std::size_t j = 0; j < att.size(); ++j) {
      if (i == j) continue;
      const Outcome o = fly(gains, att[i], att[j], gains.tbg_s + 1.5);
      if (!(o.angle_final < 1e-2)) ++failures;
      if (o.angle_final > worst || !std::isfinite(o.angle_final)) worst = o.angle_final;
    }
  }
  std::printf("[ figures  ] literal (10): %d of 56 pairs fail, worst final error %.1f deg\n", failures, worst / kDeg);
  EXPECT_GT(failures, 0);
}

TEST(AttitudeSmc, TorqueDoesNotDependOnTheSignOfEitherQuaternion) {
  kairos::control::AttitudeSmc a(kairos::control::catch_gains().attitude);
  kairos::control::AttitudeSmc b(kairos::control::catch_gains().attitude);
  const Eigen::Quaterniond q = quat_from_rpy(0.4, -1.0, 2.0), qd = quat_from_rpy(-0.3, 0.2, -2.5);
  const Eigen::Vector3d w(0.3, -0.2, 0.5), wd(0.1, 0.2, -0.3);
  for (int k = 0; k < 700; ++k) {
    const double t = k * 1e-3;
    const Eigen::Vector3d ta = a.update(q, w, qd, wd, t, 1e-3);
    const Eigen::Vector3d tb = b.update(Eigen::Quaterniond(-q.coeffs()), w, Eigen::Quaterniond(-qd.coeffs()), wd, t, 1e-3);
    ASSERT_LT((ta - tb).norm(), 1e-12) << k;
  }
}

TEST(AttitudeSmc, StartsOnTheSlidingSurfaceAndLatchesSdToZero) {
  auto gains = kairos::control::catch_gains().attitude;
  kairos::control::AttitudeSmc smc(gains);
  const Eigen::Quaterniond q = quat_from_rpy(0.4, 0.0, 0.0);
  const Eigen::Vector3d w(1.0, -2.0, 0.5);
  const Eigen::Vector3d tau0 = smc.update(q, w, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), 0.0, 1e-3);
  EXPECT_EQ(smc.state().s_q.norm(), 0.0);  // S_q(t0) = 0 exactly (14), (16)
  EXPECT_EQ(tau0.norm(), 0.0);             // sigma(t0) = 0 too
  // S_d = S(t0) e^{-k t} falls below 0_p = 1.07e-3 rad/s after
  // ln(|S(t0)| / 0_p) / k = ln(2.3 / 1.07e-3) / 20 = 0.38 s; then exactly 0.
  bool latched = false;
  for (int k = 1; k < 500; ++k) {
    smc.update(q, w, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), k * 1e-3, 1e-3);
    if (smc.state().s_d_zero) {
      latched = true;
      EXPECT_NEAR(k * 1e-3, std::log(w.norm() / gains.zero_p) / gains.k, 2e-3);
      break;
    }
  }
  EXPECT_TRUE(latched);
  EXPECT_EQ(smc.state().s_d.norm(), 0.0);
}

// Safety envelope: a torque demand far beyond torque_max_nm is clamped per
// axis, reported, and the sliding integral sigma does not wind up while the
// axis is held at the limit (conditional integration).
TEST(AttitudeSmcEnvelope, ClampsTorquePerAxisAndStopsSigmaWindingWhileSaturated) {
  kairos::control::AttitudeSmcParams p;
  p.tbg_s = 0.0;
  p.torque_max_nm = Eigen::Vector3d(0.1, 0.2, 0.3);
  kairos::control::AttitudeSmc smc(p);
  const Eigen::Quaterniond q = quat_from_rpy(1.0, -1.0, 1.0);  // large error on every axis
  Eigen::Vector3d sigma_first;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d tau = smc.update(q, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                                           Eigen::Vector3d::Zero(), k * 1e-3, 1e-3);
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(tau[i]), p.torque_max_nm[i] * (1 + 1e-12));
    if (k == 200) sigma_first = smc.state().sigma;
  }
  EXPECT_TRUE(smc.state().saturated);
  // Held error, so without anti-windup sigma would grow by sw * dt each step
  // (|sw| = 1 outside the boundary layer): 1.8 s more on every axis.
  EXPECT_LT((smc.state().sigma - sigma_first).cwiseAbs().maxCoeff(), 1e-9);
}
