// Model-free quaternion attitude sliding-mode controller, paper eqs (4)-(23),
// with the attitude time base generator of section IV (alpha -> 2 rho(t)).
//
// Quaternion convention: Hamilton product, scalar first (w, x, y, z), q maps
// body -> world (q_wb), omega in the body frame [rad/s]; ENU world, FLU body
// (kairos/core/state.hpp). q and -q are the same attitude; the controller's
// output does not depend on the sign of either q or q_d.
//
//   q_e   = q_d* (x) q              body-frame error (DEPARTURE from (10), see below)
//   w_e   = w - R_e^T w_d           (DEPARTURE from (9): w_d expressed in the body frame)
//   S     = w_e + alpha q_e         (15)   alpha -> 2 rho(t) inside the TBG window
//   S_d   = S(t0) e^{-k (t - t0)}   (16)   latched to 0 below the practical zero (20)-(22)
//   S_q   = S - S_d                 (14)
//   sigma'= sw(S_q)                 (13)   sgn (paper) or sat(S_q / phi)
//   S_r   = S_q + gamma sigma       (17)   (w_r = w_d - alpha q_e + S_d - gamma sigma, (12))
//   tau   = -K_d S_r                (23)
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kairos/control/switching.hpp"
#include "kairos/control/tbg.hpp"

namespace kairos::control {

/// Defaults = catch_gains().attitude.
struct AttitudeSmcParams {
  /// K_d of (23), diagonal [N m s/rad], > 0. Torque per unit of S_r.
  Eigen::Vector3d kd = Eigen::Vector3d(0.8, 0.8, 0.8);
  /// alpha of (15) after the TBG window [1/s], > 0. Bandwidth of q_e -> 0 is
  /// about alpha/2 (q_e' = -alpha/2 q0e q_e on S_q = 0, eq. (36)).
  double alpha = 50.0;
  /// gamma of (12)/(17), diagonal [rad/s^2], > 0: rate of the integral
  /// (sliding) term; must exceed the bound of ||S_r'|| (proof of Thm 1).
  Eigen::Vector3d gamma = Eigen::Vector3d(20.0, 20.0, 20.0);
  /// k of (16) [1/s], > 0: decay rate of the vanishing term S_d.
  double k = 20.0;
  /// Switching function of (13) and its boundary layer phi [rad/s] (> 0, sat only).
  Switching switching = Switching::kSaturation;
  double phi = 1.0;
  /// Attitude TBG window length [s] from the first update(); 0 disables the
  /// TBG (constant alpha from the start). Range 0 .. a few s.
  double tbg_s = 0.5;
  /// TBG delta, eps of (63) [-]: 0 < delta << 1, 0 < eps << 1.
  double tbg_delta = 1e-3;
  double tbg_epsilon = 0.1;
  /// Lower clamp on q0e in rho0 = (1 + eps) / q0e [-], in (0, 1]. DEPARTURE:
  /// the paper divides by q0e, unbounded as the error approaches 180 deg.
  double q0e_min = 0.2;
  /// Practical zero 0_p of S_d (20) [rad/s]: eps_ref / 2^b with b = 16 and
  /// eps_ref = 4000 deg/s = 69.8 rad/s, the span of a +-2000 deg/s 16-bit MEMS
  /// gyro (e.g. ICM-20602): 1.07e-3 rad/s, one LSB. Below it S_d := 0 (22).
  double zero_p = 69.81317007977318 / 65536.0;
  /// Documentation only: the literal world-frame error q_e = q (x) q_d*,
  /// w_e = w - w_d of (9)-(11). Unstable beyond ~90 deg; never use in flight.
  bool literal_world_frame_error = false;
  /// Safety envelope (DEPARTURE, not in the paper): largest |tau_i| per body
  /// axis [N m], > 0, range 0.1-20 N m. Default 10 N m: a bound that stops a
  /// diverging loop, not the rotor limit. The catch on 0.35-0.65 kg
  /// airframes peaks at 4-9.5 N m for a few ms (take-off and phase starts,
  /// where the TBG raises alpha); clamping those at a physical 1 N m loses
  /// most of the envelope, so a physical limit needs gentler transients
  /// first. A saturated axis is clamped and its sigma (13) is not advanced
  /// that step when the increment drives |S_r| outward (conditional-
  /// integration anti-windup).
  Eigen::Vector3d torque_max_nm = Eigen::Vector3d(10.0, 10.0, 10.0);
};

/// Per-step internals, for diagnostics and tests.
struct AttitudeSmcState {
  Eigen::Quaterniond q_e = Eigen::Quaterniond::Identity();  ///< body error, w >= 0
  Eigen::Vector3d omega_e = Eigen::Vector3d::Zero();
  Eigen::Vector3d s = Eigen::Vector3d::Zero();      ///< S (15)
  Eigen::Vector3d s_d = Eigen::Vector3d::Zero();    ///< S_d (16)
  Eigen::Vector3d s_q = Eigen::Vector3d::Zero();    ///< S_q (14)
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  ///< sigma (13) [s]
  Eigen::Vector3d s_r = Eigen::Vector3d::Zero();    ///< S_r (17)
  Eigen::Vector3d torque = Eigen::Vector3d::Zero(); ///< tau (23)
  double alpha = 0.0;        ///< the alpha used this step (2 rho(t) in the TBG)
  bool in_tbg = false;
  bool s_d_zero = false;     ///< S_d latched to 0 (practical zero reached)
  bool saturated = false;    ///< some axis of tau was clamped to torque_max_nm
};

class AttitudeSmc {
 public:
  explicit AttitudeSmc(const AttitudeSmcParams& params = {});
  void set_params(const AttitudeSmcParams& params) { params_ = params; }
  const AttitudeSmcParams& params() const { return params_; }
  /// Forget sigma, S_d and the TBG; the next update() is a new t0.
  void reset();

  /// One control step: measured attitude q (body -> world) and body rate
  /// omega [rad/s]; desired q_d and omega_d (omega_d in the DESIRED body
  /// frame, [rad/s]); time t [s], step dt [s]. Returns the torque [N m].
  Eigen::Vector3d update(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega, const Eigen::Quaterniond& q_d,
                         const Eigen::Vector3d& omega_d, double t, double dt);

  const AttitudeSmcState& state() const { return st_; }
  const Tbg& tbg() const { return tbg_; }

 private:
  AttitudeSmcParams params_;
  AttitudeSmcState st_;
  Tbg tbg_;
  bool started_ = false;
  double decay_dt_ = -1.0, decay_ = 1.0;  // cached e^{-k dt}
};

}  // namespace kairos::control
