#include "kairos/control/attitude_smc.hpp"

#include <algorithm>
#include <cmath>

namespace kairos::control {

AttitudeSmc::AttitudeSmc(const AttitudeSmcParams& params) : params_(params) {}

void AttitudeSmc::reset() {
  st_ = AttitudeSmcState{};
  started_ = false;
  decay_dt_ = -1.0;
}

Eigen::Vector3d AttitudeSmc::update(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega,
                                    const Eigen::Quaterniond& q_d, const Eigen::Vector3d& omega_d, double t,
                                    double dt) {
  const AttitudeSmcParams& p = params_;
  if (!started_) {
    // The attitude TBG window starts at the first update.
    tbg_.configure(t, t + p.tbg_s, p.tbg_delta, p.tbg_epsilon);
  }

  Eigen::Quaterniond qe;
  if (!p.literal_world_frame_error) {
    // DEPARTURE from (10)-(11): q (x) q_d* is the error in the WORLD frame,
    // while the proof uses the body-frame kinematics (34) with body omega.
    // The body-frame error q_e = q_d* (x) q, whose kinematics are exactly
    // (34) with w_e = w - R_e^T w_d (R_e = R(q_e) = R_d^T R), makes the proof
    // hold; near hover both coincide. With the literal form a 170 deg yaw
    // command settles ~178 deg off and loops diverge at the first inversion.
    qe = q_d.conjugate() * q;
  } else {
    qe = q * q_d.conjugate();  // (10), literal, documentation only
  }
  // Double cover: q_e and -q_e are the same error; take the one with
  // q0e >= 0 (shorter rotation), so the sign of q or q_d never matters.
  if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
  st_.q_e = qe;
  const Eigen::Vector3d qv = qe.vec();
  if (!p.literal_world_frame_error) {
    st_.omega_e = omega - qe.conjugate() * omega_d;  // R_e^T omega_d
  } else {
    st_.omega_e = omega - omega_d;  // (9)
  }

  // alpha: TBG (62)-(63) with alpha -> 2 rho(t), rho0 = (1 + eps) / q0e, or
  // the constant alpha after the window (section IV: "reset to alpha").
  st_.in_tbg = tbg_.active(t);
  if (st_.in_tbg) {
    const double q0e = std::max(qe.w(), p.q0e_min);  // clamp: see q0e_min
    st_.alpha = 2.0 * tbg_.rho(t, (1.0 + p.tbg_epsilon) / q0e);
  } else {
    st_.alpha = p.alpha;
  }
  st_.s = st_.omega_e + st_.alpha * qv;  // (15)

  // (16): S_d = S(t0) e^{-k (t - t0)}, as a per-step multiplication by the
  // constant e^{-k dt} (deterministic: same inputs, same bits), latched to
  // exactly 0 once below the practical zero, (20)-(22).
  if (!started_) {
    st_.s_d = st_.s;  // S_q(t0) = 0 for any initial condition
    st_.s_d_zero = false;
  } else if (!st_.s_d_zero) {
    if (dt != decay_dt_) {
      decay_dt_ = dt;
      decay_ = std::exp(-p.k * dt);
    }
    st_.s_d *= decay_;
    if (st_.s_d.norm() < p.zero_p) {
      st_.s_d.setZero();
      st_.s_d_zero = true;
    }
  }
  started_ = true;

  st_.s_q = st_.s - st_.s_d;                                // (14)
  const Eigen::Vector3d sw = switching(p.switching, st_.s_q, p.phi);
  st_.sigma += sw * dt;                                      // (13), explicit Euler
  st_.s_r = st_.s_q + p.gamma.cwiseProduct(st_.sigma);       // (17)
  st_.torque = -p.kd.cwiseProduct(st_.s_r);                  // (23)
  // Safety envelope (see torque_max_nm): per axis, undo the step's
  // integration if it pushed S_r outward, then clamp.
  st_.saturated = false;
  for (int i = 0; i < 3; ++i) {
    const double lim = p.torque_max_nm[i];
    if (std::fabs(st_.torque[i]) <= lim) continue;
    st_.saturated = true;
    if (sw[i] * st_.s_r[i] > 0.0) {
      st_.sigma[i] -= sw[i] * dt;
      st_.s_r[i] = st_.s_q[i] + p.gamma[i] * st_.sigma[i];
      st_.torque[i] = -p.kd[i] * st_.s_r[i];
    }
    st_.torque[i] = std::clamp(st_.torque[i], -lim, lim);
  }
  return st_.torque;
}

}  // namespace kairos::control
