// Airframe parameters and the rigid-body plant of one quadrotor.
//
// Paper eqs (1)-(3) and (8), written in ENU (see kairos/core/state.hpp):
//   m xi''   = T R e_z - m g e_z + F_ext(t)                 (1), z flipped
//   q'       = 1/2 q (x) (0, omega)                          (8) == (2)
//   J omega' = -omega x J omega + tau + d(t)                 (3)
// with d(t) = r_cp x (R^T F_ext(t)) + tau_ext(t): the moment of the external
// force about the centre of pressure, plus a pure external torque.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "kairos/core/state.hpp"

namespace kairos::dynamics {

/// Physical parameters of one airframe. The controller never sees these.
struct AirframeParams {
  double mass_kg = 0.5;
  /// Inertia about the CoM in the body frame [kg m^2]. Diagonal terms are
  /// those of Bouabdallah & Siegwart's OS4 quadrotor (about 7.5e-3, 7.5e-3,
  /// 1.3e-2 kg m^2 at 0.65 kg; "Backstepping and sliding-mode techniques
  /// applied to an indoor micro quadrotor", ICRA 2005, the paper's ref. [2])
  /// scaled to 0.5 kg, with a slight x/y asymmetry; the products of inertia
  /// (2-4 % of the diagonal) model an off-centre battery and payload, which
  /// makes J non-diagonal as in the paper's section V. Positive definite,
  /// principal moments satisfy the triangle inequality.
  Eigen::Matrix3d inertia_kgm2 = (Eigen::Matrix3d() << 5.8e-3, -1.2e-4, 2.0e-4,  //
                                  -1.2e-4, 6.1e-3, -1.5e-4,                         //
                                  2.0e-4, -1.5e-4, 1.0e-2)
                                     .finished();
  /// Centre of pressure relative to the CoM, body frame [m]; F_ext acts there.
  Eigen::Vector3d cop_offset_b_m = Eigen::Vector3d(0.01, -0.005, 0.03);

  /// Optional actuator model (off by default: the paper has none).
  bool limits_enabled = false;
  double thrust_min_n = 0.0;
  double thrust_max_n = 20.0;
  double torque_max_nm = 1.0;  ///< per body axis
  /// First-order motor lag on thrust and torque; 0 disables it.
  double motor_time_constant_s = 0.0;
};

/// External force and torque acting from `start_s` on: a constant part plus a
/// sinusoid (gusts), world-frame force, body-frame pure torque.
struct DisturbanceParams {
  double start_s = 1e300;  ///< never, by default
  Eigen::Vector3d force_w_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_amplitude_w_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_b_nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_amplitude_b_nm = Eigen::Vector3d::Zero();
  double frequency_hz = 0.0;

  Eigen::Vector3d force_w(double t) const;
  Eigen::Vector3d torque_b(double t) const;
};

/// Counters of actuator saturation (only move when limits are enabled).
struct ActuatorCounters {
  std::uint64_t thrust_saturated_steps = 0;
  std::uint64_t torque_saturated_steps = 0;
};

/// One airframe integrated with fixed-step classical RK4. The command is held
/// constant over the step (zero-order hold, the controller samples once per
/// step); F_ext(t) is evaluated at the RK4 stage times. The quaternion is
/// renormalised after every step.
class RigidBody {
 public:
  RigidBody(const AirframeParams& params, const DisturbanceParams& disturbance,
            const core::VehicleState& initial);

  /// Advance from t to t + dt under `command`.
  void step(const core::Command& command, double t, double dt);

  const core::VehicleState& state() const { return state_; }
  void set_state(const core::VehicleState& s) { state_ = s; }
  const AirframeParams& params() const { return params_; }
  const ActuatorCounters& counters() const { return counters_; }
  /// Thrust and torque actually applied during the last step (after limits and lag).
  const core::Command& applied() const { return applied_; }

  /// Kinetic energy [J] and world-frame angular momentum [kg m^2/s] (diagnostics).
  double rotational_energy() const;
  Eigen::Vector3d angular_momentum_w() const;

 private:
  core::Command actuate(const core::Command& cmd, double dt);

  AirframeParams params_;
  DisturbanceParams disturbance_;
  Eigen::Matrix3d inertia_inv_;
  core::VehicleState state_;
  core::Command applied_;
  ActuatorCounters counters_;
};

}  // namespace kairos::dynamics
