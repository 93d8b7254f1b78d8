#include "kairos/control/desired_attitude.hpp"

#include <algorithm>
#include <cmath>

#include "kairos/core/quaternion.hpp"

namespace kairos::control {

DesiredAttitude::DesiredAttitude(const DesiredAttitudeParams& params) : params_(params) {}

void DesiredAttitude::reset() {
  out_ = DesiredAttitudeOutput{};
  initialized_ = false;
}

void DesiredAttitude::reset_to(const Eigen::Quaterniond& q_d) {
  out_ = DesiredAttitudeOutput{};
  out_.q_d = q_d.normalized();
  initialized_ = true;
}

const DesiredAttitudeOutput& DesiredAttitude::update(const Eigen::Vector3d& u, const Eigen::Vector3d& u_dot,
                                                     double yaw_ref_rad, double dt) {
  const DesiredAttitudeParams& p = params_;
  if (!initialized_ || yaw_ref_rad != yaw_cached_) {
    // Trigonometry only when the heading reference changes.
    yaw_cached_ = yaw_ref_rad;
    heading_w_ = Eigen::Vector3d(std::cos(yaw_ref_rad), std::sin(yaw_ref_rad), 0.0);
    if (!initialized_) {
      out_.q_d = Eigen::Quaterniond(std::cos(0.5 * yaw_ref_rad), 0.0, 0.0, std::sin(0.5 * yaw_ref_rad));
      initialized_ = true;
    }
  }

  const double thrust = u.norm();
  out_.thrust_n = thrust;  // (54)
  if (thrust < p.thrust_zero_n) {
    // |u| practically zero: b3 undefined, hold q_d.
    out_.holding = true;
    out_.omega_d.setZero();
    out_.heading_rate = 0.0;
    return out_;
  }
  out_.holding = false;
  const Eigen::Vector3d b3_u = u / thrust;  // (54): R_d e_z = u / T_d

  // Carry the previous desired frame: minimal rotation of its b3 onto the new
  // b3, at most tilt_rate_max * dt per step.
  const Eigen::Vector3d b3_prev = out_.q_d * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond arc = core::shortest_arc(b3_prev, b3_u);
  const double confidence = std::clamp(thrust / p.thrust_full_n, 0.05, 1.0);
  const double rate_limit = confidence * p.tilt_rate_max;
  // Half the largest step angle; cos/sin by Taylor series (the angle is
  // ~1e-2 rad per 1 ms step, truncation error < 1e-12), no trig per step.
  const double hl = 0.5 * rate_limit * dt;
  const double hl2 = hl * hl;
  const double limit_cos = 1.0 - 0.5 * hl2 * (1.0 - hl2 / 12.0);
  const double limit_sin = hl * (1.0 - hl2 / 6.0);
  if (arc.w() < limit_cos) {  // step angle above the limit: same axis, limited angle
    const Eigen::Vector3d axis = arc.vec().normalized();
    arc = Eigen::Quaterniond(limit_cos, limit_sin * axis.x(), limit_sin * axis.y(), limit_sin * axis.z());
  }
  Eigen::Quaterniond qd = arc * out_.q_d;
  const Eigen::Vector3d b3 = qd * Eigen::Vector3d::UnitZ();

  // Heading pull-back about b3, only while reasonably upright, rate-limited.
  double rate = 0.0;
  const double w = std::clamp((b3.z() - p.upright_none) / (p.upright_full - p.upright_none), 0.0, 1.0);
  if (w > 0.0) {
    Eigen::Vector3d h = heading_w_ - b3 * b3.dot(heading_w_);  // heading projected normal to b3
    const double hn = h.norm();
    if (hn > 1e-6) {
      h /= hn;
      const Eigen::Vector3d b1 = qd * Eigen::Vector3d::UnitX();
      const double s = b3.dot(b1.cross(h));  // sin of the heading error
      const double c = b1.dot(h);
      const double err = c >= 0.0 ? s : (s >= 0.0 ? 1.0 : -1.0);  // saturated beyond 90 deg
      rate = w * std::clamp(p.heading_gain * err, -p.heading_rate_max, p.heading_rate_max);
      const double half = 0.5 * rate * dt;  // small rotation about b3 (world), no trig
      qd = Eigen::Quaterniond(1.0, half * b3.x(), half * b3.y(), half * b3.z()).normalized() * qd;
    }
  }
  qd.normalize();
  out_.q_d = qd;  // continuous by construction (product of small rotations)
  out_.heading_rate = rate;

  // omega_d = R_d^T (b3 x b3' + rate b3), b3' = (I - b3 b3^T) u' / |u|.
  const Eigen::Vector3d b3_dot = (u_dot - b3 * b3.dot(u_dot)) / thrust;
  Eigen::Vector3d tilt_rate = confidence * b3.cross(b3_dot);
  const double tr = tilt_rate.norm();
  if (tr > rate_limit) tilt_rate *= rate_limit / tr;
  out_.omega_d = qd.conjugate() * (tilt_rate + rate * b3);
  return out_;
}

}  // namespace kairos::control
