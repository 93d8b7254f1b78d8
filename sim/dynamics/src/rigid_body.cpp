#include <algorithm>
#include <cmath>

#include "kairos/core/quaternion.hpp"
#include "kairos/dynamics/airframe.hpp"

namespace kairos::dynamics {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;

// State derivative of the 13-dimensional rigid body (p, v, q, omega).
struct Derivative {
  Eigen::Vector3d dp, dv;
  Eigen::Vector4d dq;  // w, x, y, z
  Eigen::Vector3d dw;
};

struct Flat {  // the integrated state with q as a plain 4-vector (w, x, y, z)
  Eigen::Vector3d p, v;
  Eigen::Vector4d q;
  Eigen::Vector3d w;
};

Eigen::Quaterniond to_quat(const Eigen::Vector4d& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

}  // namespace

Eigen::Vector3d DisturbanceParams::force_w(double t) const {
  if (t < start_s) return Eigen::Vector3d::Zero();
  return force_w_n + force_amplitude_w_n * std::sin(kTwoPi * frequency_hz * (t - start_s));
}

Eigen::Vector3d DisturbanceParams::torque_b(double t) const {
  if (t < start_s) return Eigen::Vector3d::Zero();
  return torque_b_nm + torque_amplitude_b_nm * std::cos(kTwoPi * frequency_hz * (t - start_s));
}

RigidBody::RigidBody(const AirframeParams& params, const DisturbanceParams& disturbance,
                     const core::VehicleState& initial)
    : params_(params), disturbance_(disturbance), inertia_inv_(params.inertia_kgm2.inverse()), state_(initial) {
  state_.q_wb.normalize();
}

core::Command RigidBody::actuate(const core::Command& cmd, double dt) {
  core::Command c = cmd;
  if (params_.limits_enabled) {
    const double t = std::clamp(c.thrust_n, params_.thrust_min_n, params_.thrust_max_n);
    if (t != c.thrust_n) ++counters_.thrust_saturated_steps;
    c.thrust_n = t;
    const Eigen::Vector3d tau = c.torque_b.cwiseMax(-params_.torque_max_nm).cwiseMin(params_.torque_max_nm);
    if (tau != c.torque_b) ++counters_.torque_saturated_steps;
    c.torque_b = tau;
  }
  if (params_.motor_time_constant_s > 0.0) {
    // Exact discretisation of a first-order lag over one step.
    const double a = 1.0 - std::exp(-dt / params_.motor_time_constant_s);
    c.thrust_n = applied_.thrust_n + a * (c.thrust_n - applied_.thrust_n);
    c.torque_b = applied_.torque_b + a * (c.torque_b - applied_.torque_b);
  }
  return c;
}

void RigidBody::step(const core::Command& command, double t, double dt) {
  applied_ = actuate(command, dt);
  const double m = params_.mass_kg;
  const Eigen::Matrix3d& J = params_.inertia_kgm2;
  const Eigen::Vector3d gravity(0.0, 0.0, -core::kGravity);

  auto f = [&](const Flat& x, double time) {
    Derivative d;
    const Eigen::Quaterniond q = to_quat(x.q).normalized();
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d f_ext_w = disturbance_.force_w(time);
    // Eq. (1) in ENU: m xi'' = T R e_z - m g e_z + F_ext.
    d.dp = x.v;
    d.dv = (applied_.thrust_n / m) * R.col(2) + gravity + f_ext_w / m;
    // Eq. (8): q' = 1/2 q (x) (0, omega). The raw (unnormalised) stage value
    // is used so that RK4 stays a consistent integrator of the 4-D ODE.
    d.dq = core::quat_derivative_wxyz(to_quat(x.q), x.w);
    // Eq. (3): J w' = -w x J w + tau + d(t), d = r_cp x F_ext(body) + tau_ext.
    const Eigen::Vector3d d_b = params_.cop_offset_b_m.cross(R.transpose() * f_ext_w) + disturbance_.torque_b(time);
    d.dw = inertia_inv_ * (-x.w.cross(J * x.w) + applied_.torque_b + d_b);
    return d;
  };
  auto add = [](const Flat& x, const Derivative& d, double h) {
    Flat y;
    y.p = x.p + h * d.dp;
    y.v = x.v + h * d.dv;
    y.q = x.q + h * d.dq;
    y.w = x.w + h * d.dw;
    return y;
  };

  Flat x0{state_.p_w, state_.v_w, Eigen::Vector4d(state_.q_wb.w(), state_.q_wb.x(), state_.q_wb.y(), state_.q_wb.z()),
          state_.omega_b};
  const Derivative k1 = f(x0, t);
  const Derivative k2 = f(add(x0, k1, 0.5 * dt), t + 0.5 * dt);
  const Derivative k3 = f(add(x0, k2, 0.5 * dt), t + 0.5 * dt);
  const Derivative k4 = f(add(x0, k3, dt), t + dt);
  const double h6 = dt / 6.0;
  state_.p_w = x0.p + h6 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  state_.v_w = x0.v + h6 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  const Eigen::Vector4d q = x0.q + h6 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
  state_.q_wb = to_quat(q).normalized();
  state_.omega_b = x0.w + h6 * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw);
}

double RigidBody::rotational_energy() const {
  return 0.5 * state_.omega_b.dot(params_.inertia_kgm2 * state_.omega_b);
}

Eigen::Vector3d RigidBody::angular_momentum_w() const {
  return state_.q_wb.toRotationMatrix() * (params_.inertia_kgm2 * state_.omega_b);
}

}  // namespace kairos::dynamics
