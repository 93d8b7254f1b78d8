// The full model-free controller of one vehicle: position SMC -> u ->
// (T_d, q_d, omega_d) -> attitude SMC -> torque. PX4 mc_att_control style:
// a pure class, parameters in, state passed explicitly, one update() per step.
// No heap allocation, no std::function, no I/O.
//
// Quaternion convention: Hamilton product, scalar first (w, x, y, z), q maps
// body -> world (q_wb); omega in the body frame; ENU world, FLU body
// (kairos/core/state.hpp). Paper: Sanchez, Parra-Vega et al., "Time-
// Parametrization Control of Quadrotors with a Robust Quaternion-based
// Sliding Mode Controller for Aggressive Maneuvering"; equation numbers refer to it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kairos/control/attitude_smc.hpp"
#include "kairos/control/desired_attitude.hpp"
#include "kairos/control/position_smc.hpp"
#include "kairos/core/state.hpp"

namespace kairos::control {

/// Where u' (needed for omega_d) comes from.
enum class UDotSource {
  /// Derivative output of a 2nd-order low-pass of u (state-variable filter,
  /// natural frequency u_filter_hz, damping u_filter_zeta). Smooth. Default.
  kFilteredDerivative,
  /// Eq. (61) literally: u' = -K_d gamma sw(S_q) (ENU sign). With sgn and
  /// sensor noise it chatters (torque spikes of tens of N m): documentation.
  kPaperSwitching,
};

/// Collective thrust command.
enum class ThrustMode {
  kNorm,       ///< T = |u| (54), as in the paper.
  kProjected,  ///< T = max(0, u . b3_measured): DEPARTURE, only the realisable part of u.
};

/// Defaults = catch_gains().
struct ControllerParams {
  PositionSmcParams position;
  AttitudeSmcParams attitude;
  DesiredAttitudeParams desired;
  UDotSource u_dot_source = UDotSource::kFilteredDerivative;
  ThrustMode thrust_mode = ThrustMode::kNorm;
  /// 2nd-order filter of u [Hz] (> 0, well below 1/(2 pi dt)) and damping [-].
  double u_filter_hz = 20.0;
  double u_filter_zeta = 0.8;
  /// Build T_d and q_d from the filtered u (true) or the raw u (false).
  /// Filtering rejects the position/velocity noise that K_d passes straight
  /// into u; it adds a lag of about 2 zeta / (2 pi f) to the force.
  bool direction_from_filtered_u = true;
};

struct ControllerDiagnostics {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();        ///< raw u of (51) [N]
  Eigen::Vector3d u_used = Eigen::Vector3d::Zero();   ///< u given to the desired attitude [N]
  Eigen::Vector3d u_dot = Eigen::Vector3d::Zero();    ///< u' used for omega_d [N/s]
  double thrust_d = 0.0;                               ///< T_d [N]
  double thrust_cmd = 0.0;                             ///< commanded thrust [N]
  Eigen::Quaterniond q_d = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_e = Eigen::Quaterniond::Identity();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double attitude_s_q_norm = 0.0;  ///< |S_q| attitude [rad/s]
  double position_s_q_norm = 0.0;  ///< |S_q bar| position [m/s]
  double position_error_norm = 0.0;  ///< |xi_e| [m]
  double rho_attitude = 0.0;       ///< alpha used by the attitude loop [1/s]
  double rho_position = 0.0;       ///< rho(t) of the position loop [1/s]
  bool holding_q_d = true;
  bool attitude_in_tbg = false;
  bool position_in_tbg = false;
  bool attitude_s_d_zero = false;
  bool position_s_d_zero = false;
  bool thrust_saturated = false;  ///< |u| capped (PositionSmcParams::u_max_n)
  bool torque_saturated = false;  ///< some torque axis clamped (AttitudeSmcParams::torque_max_nm)
  bool saturated = false;         ///< either: the command is at the safety envelope
};

class Controller {
 public:
  explicit Controller(const ControllerParams& params);
  void set_params(const ControllerParams& params);
  const ControllerParams& params() const { return params_; }
  /// Forget all internal state (integrators, TBG windows, carried q_d).
  void reset();

  /// One control step at time t [s] with step dt [s] on the measured state.
  core::Command update(double t, double dt, const core::VehicleState& measured, const Reference& ref);
  const ControllerDiagnostics& diagnostics() const { return diag_; }

  const PositionSmc& position() const { return pos_; }
  const AttitudeSmc& attitude() const { return att_; }
  const DesiredAttitude& desired() const { return des_; }

 private:
  ControllerParams params_;
  PositionSmc pos_;
  AttitudeSmc att_;
  DesiredAttitude des_;
  ControllerDiagnostics diag_;
  Eigen::Vector3d uf_ = Eigen::Vector3d::Zero(), uf_dot_ = Eigen::Vector3d::Zero();
  bool started_ = false;
};

/// Gain set of the catch scenario (paper V-A): TBG to a contact point with
/// sensor noise and disturbances; robust to mass/inertia x0.7 .. x1.3.
ControllerParams catch_gains();
/// Gain set of the aggressive manoeuvres (paper V-B): helix and vertical
/// loops with thrust inversion, no noise.
ControllerParams aggressive_gains();

}  // namespace kairos::control
