// Geometric tracking controller on SE(3): T. Lee, M. Leok, N. H. McClamroch,
// "Geometric tracking control of a quadrotor UAV on SE(3)", CDC 2010
// (equation numbers below refer to that paper), with an optional position
// integral. Model-based: it uses a NOMINAL mass and inertia (its belief
// about the airframe, LeeParams), never the plant's.
//
// Written for kairos' conventions: ENU world (z up), FLU body, q maps body ->
// world (R = R_wb), omega in the body frame (kairos/core/state.hpp). The
// paper's z axis points down; with z up its (15)-(18) read
//
//   e_x = x - x_d,  e_v = v - v_d,  e_i = int e_x dt           (6), (7); e_i: integral, not in the paper
//   F_d = -k_x e_x - k_v e_v - k_i e_i + m g e_3 + m a_d       (15), (12) with the sign of e_3 flipped
//   f   = F_d . R e_3                                           (15)
//   b3d = F_d / |F_d|, b2d = b3d x b1c / |b3d x b1c|, b1d = b2d x b3d, R_d = [b1d b2d b3d]
//   e_R = 1/2 vee(R_d^T R - R^T R_d)                            (10)
//   e_W = W - R^T R_d W_d                                       (11)
//   M   = -k_R e_R - k_W e_W + W x J W - J (hat(W) R^T R_d W_d - R^T R_d W_d')   (16)
//   Psi = 1/2 tr(I - R_d^T R)                                   (attitude error function, (9))
//
// W_d = vee(R_d^T R_d') with R_d' from F_d' (DEPARTURE: the paper leaves the
// derivatives of R_d to be computed; here F_d' = m j_d - k_x e_v - k_i e_x:
// the -k_v e_a term is dropped, because the acceleration is not measured and
// its model estimate f R e_3 / m - g e_3 is biased by the mass error). W_d'
// is taken as 0 (DEPARTURE: it needs the reference snap and the vehicle's
// jerk; on the paths flown here |J W_d'| is below 1e-3 N m). Gains are
// diagonal (per world axis for the position, per body axis for attitude);
// the paper's are scalars.
//
// Safety envelope (the same as the SMC's): f in [0, thrust_max_n], each
// |M_i| <= torque_max_nm, the integral e_i clamped to +-integral_max and not
// advanced while the thrust is saturated (conditional-integration
// anti-windup).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kairos/control/position_smc.hpp"
#include "kairos/core/state.hpp"

namespace kairos::control {

/// Defaults: kairos' nominal airframe as the controller believes it (0.5 kg
/// and the inertia of dynamics::AirframeParams), gains for it.
struct LeeParams {
  /// Nominal mass [kg], > 0: the controller's belief, not the plant's.
  double mass_kg = 0.5;
  /// Nominal inertia [kg m^2], body frame, symmetric positive definite (belief).
  Eigen::Matrix3d inertia_kgm2 = (Eigen::Matrix3d() << 5.8e-3, -1.2e-4, 2.0e-4,  //
                                  -1.2e-4, 6.1e-3, -1.5e-4,                         //
                                  2.0e-4, -1.5e-4, 1.0e-2)
                                     .finished();
  /// Gravity the controller compensates [m/s^2] (core::kGravity by default).
  double gravity_mps2 = core::kGravity;
  /// k_x [N/m], k_v [N s/m] (> 0) and k_i [N/(m s)] (>= 0; 0: the paper's
  /// controller, no integral), per world axis. Default: the per-axis
  /// position loop m s^3 + k_v s^2 + k_x s + k_i with a triple pole at
  /// -l = -10 rad/s on the nominal 0.5 kg (k_v = 3 m l, k_x = 3 m l^2,
  /// k_i = m l^3).
  Eigen::Vector3d kx = Eigen::Vector3d(150.0, 150.0, 150.0);
  Eigen::Vector3d kv = Eigen::Vector3d(15.0, 15.0, 15.0);
  Eigen::Vector3d ki = Eigen::Vector3d(500.0, 500.0, 500.0);
  /// k_R [N m/rad] and k_W [N m s/rad] (> 0), per body axis. Default:
  /// 75 rad/s, damping 0.9 on the nominal principal moments (k_R = J w^2,
  /// k_W = 2 z w J): 7.5x the position loop. At 30 rad/s (3x) a 0.35 kg
  /// plant with 1.3x the inertia fell into a 4 Hz attitude limit cycle.
  Eigen::Vector3d kr = Eigen::Vector3d(32.6, 34.3, 56.3);
  Eigen::Vector3d kw = Eigen::Vector3d(0.78, 0.82, 1.35);
  /// Largest |e_i| per axis [m s], > 0: the integral's share of the force is
  /// at most k_i integral_max (default 5 N: a 30 % weight error plus wind).
  double integral_max_ms = 0.01;
  /// Safety envelope: thrust [N] and torque per body axis [N m], > 0; the
  /// same defaults as the SMC's (PositionSmcParams::u_max_n,
  /// AttitudeSmcParams::torque_max_nm).
  double thrust_max_n = 20.0;
  Eigen::Vector3d torque_max_nm = Eigen::Vector3d(10.0, 10.0, 10.0);
  /// Largest |W_d| [rad/s], > 0: caps the feed-forward rate.
  double omega_d_max = 20.0;
};

/// Per-step internals, for diagnostics and tests.
struct LeeState {
  Eigen::Vector3d e_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_v = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_i = Eigen::Vector3d::Zero();  ///< position integral [m s]
  Eigen::Vector3d f_d = Eigen::Vector3d::Zero();  ///< F_d [N], world
  Eigen::Matrix3d r_d = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();  ///< W_d [rad/s], desired body frame
  Eigen::Vector3d e_r = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_w = Eigen::Vector3d::Zero();
  double psi = 0.0;      ///< attitude error function Psi (9), in [0, 2]
  double thrust_n = 0.0;  ///< commanded f [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  bool thrust_saturated = false;
  bool torque_saturated = false;
  bool saturated = false;  ///< either
};

/// e_R (10) and Psi (9) of attitude R against the desired R_d.
struct AttitudeError {
  Eigen::Vector3d e_r;
  double psi;
};
AttitudeError lee_attitude_error(const Eigen::Matrix3d& r_d, const Eigen::Matrix3d& r);

class LeeController {
 public:
  explicit LeeController(const LeeParams& params = {});
  const LeeParams& params() const { return params_; }
  /// Forget the integral and the carried desired frame.
  void reset();

  /// One control step at t [s], step dt [s], on the measured state. Uses
  /// ref.p_w, v_w, a_w, j_w and yaw_rad (not the TBG fields).
  core::Command update(double t, double dt, const core::VehicleState& measured, const Reference& ref);
  const LeeState& state() const { return st_; }

 private:
  LeeParams params_;
  LeeState st_;
};

}  // namespace kairos::control
