#include "kairos/control/controller.hpp"

#include <algorithm>

namespace kairos::control {

Controller::Controller(const ControllerParams& params) { set_params(params); }

void Controller::set_params(const ControllerParams& params) {
  params_ = params;
  pos_.set_params(params.position);
  att_.set_params(params.attitude);
  des_.set_params(params.desired);
}

void Controller::reset() {
  pos_.reset();
  att_.reset();
  des_.reset();
  diag_ = ControllerDiagnostics{};
  uf_.setZero();
  uf_dot_.setZero();
  started_ = false;
}

core::Command Controller::update(double t, double dt, const core::VehicleState& measured, const Reference& ref) {
  const ControllerParams& p = params_;
  // Position loop (41)-(51): u = -K_d S_r.
  const Eigen::Vector3d u = pos_.update(t, dt, measured.p_w, measured.v_w, ref);

  // Smooth u and u': 2nd-order state-variable filter (semi-implicit Euler).
  if (!started_) {
    uf_ = u;
    uf_dot_.setZero();
    started_ = true;
  } else {
    const double wn = 6.283185307179586 * p.u_filter_hz;
    uf_dot_ += dt * (wn * wn * (u - uf_) - 2.0 * p.u_filter_zeta * wn * uf_dot_);
    uf_ += dt * uf_dot_;
  }
  Eigen::Vector3d u_dot;
  if (p.u_dot_source == UDotSource::kFilteredDerivative) {
    u_dot = uf_dot_;
  } else {
    // (61) in ENU: u' = -K_d gamma sw(S_q) (the S_q' term dropped as in the paper).
    u_dot = -p.position.kd.cwiseProduct(p.position.gamma.cwiseProduct(pos_.state().sw));
  }
  const Eigen::Vector3d& u_used = p.direction_from_filtered_u ? uf_ : u;

  // (54) + carried desired frame (departure from (55)-(58), see desired_attitude.hpp).
  const DesiredAttitudeOutput& d = des_.update(u_used, u_dot, ref.yaw_rad, dt);

  // Attitude loop (4)-(23) with its TBG.
  const Eigen::Vector3d tau = att_.update(measured.q_wb, measured.omega_b, d.q_d, d.omega_d, t, dt);

  core::Command cmd;
  if (p.thrust_mode == ThrustMode::kNorm) {
    cmd.thrust_n = d.thrust_n;
  } else {
    cmd.thrust_n = std::max(0.0, u_used.dot(measured.q_wb * Eigen::Vector3d::UnitZ()));
  }
  // Safety envelope: T in [0, u_max_n] whatever the filter's overshoot.
  cmd.thrust_n = std::clamp(cmd.thrust_n, 0.0, p.position.u_max_n);
  cmd.torque_b = tau;

  diag_.u = u;
  diag_.u_used = u_used;
  diag_.u_dot = u_dot;
  diag_.thrust_d = d.thrust_n;
  diag_.thrust_cmd = cmd.thrust_n;
  diag_.q_d = d.q_d;
  diag_.omega_d = d.omega_d;
  diag_.q_e = att_.state().q_e;
  diag_.torque = tau;
  diag_.attitude_s_q_norm = att_.state().s_q.norm();
  diag_.position_s_q_norm = pos_.state().s_q.norm();
  diag_.position_error_norm = pos_.state().e.norm();
  diag_.rho_attitude = att_.state().alpha;
  diag_.rho_position = pos_.state().rho;
  diag_.holding_q_d = d.holding;
  diag_.attitude_in_tbg = att_.state().in_tbg;
  diag_.position_in_tbg = pos_.state().in_tbg;
  diag_.attitude_s_d_zero = att_.state().s_d_zero;
  diag_.position_s_d_zero = pos_.state().s_d_zero;
  diag_.thrust_saturated = pos_.state().saturated;
  diag_.torque_saturated = att_.state().saturated;
  diag_.saturated = diag_.thrust_saturated || diag_.torque_saturated;
  return cmd;
}

}  // namespace kairos::control
