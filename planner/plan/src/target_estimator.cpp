#include "kairos/plan/target_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace kairos::plan {

TargetEstimator::TargetEstimator(const TargetEstimatorParams& params) : params_(params) {}

bool TargetEstimator::update(double t, const Eigen::Vector3d& z_w) {
  const double r2 = params_.fix_stddev_m * params_.fix_stddev_m;
  if (!initialised_) {
    initialised_ = true;
    t_ = t;
    p_ = z_w;
    v_.setZero();
    p00_ = r2;
    p01_ = 0.0;
    p11_ = params_.initial_speed_stddev_mps * params_.initial_speed_stddev_mps;
    return true;
  }
  if (!(t >= t_)) return false;
  // Predict over tau with F = [[1, tau], [0, 1]] and the white-acceleration
  // process noise Q = q [[tau^3/3, tau^2/2], [tau^2/2, tau]].
  const double tau = t - t_, q = params_.accel_psd_m2ps3;
  const double a00 = p00_ + 2.0 * tau * p01_ + tau * tau * p11_ + q * tau * tau * tau / 3.0;
  const double a01 = p01_ + tau * p11_ + q * tau * tau / 2.0;
  const double a11 = p11_ + q * tau;
  p_ += tau * v_;
  // Correct with H = [1, 0], R = r^2 (the same gains on every axis).
  const double s = a00 + r2;
  const double k0 = a00 / s, k1 = a01 / s;
  const Eigen::Vector3d innovation = z_w - p_;
  p_ += k0 * innovation;
  v_ += k1 * innovation;
  p00_ = (1.0 - k0) * a00;
  p01_ = (1.0 - k0) * a01;
  p11_ = a11 - k1 * a01;
  t_ = t;
  return true;
}

Eigen::Vector3d TargetEstimator::position_at(double t) const { return p_ + (t - t_) * v_; }

double TargetEstimator::position_stddev_at(double t) const {
  const double tau = t - t_, q = params_.accel_psd_m2ps3;
  const double var = p00_ + 2.0 * tau * p01_ + tau * tau * p11_ + q * tau * tau * tau / 3.0;
  return std::sqrt(std::max(var, 0.0));
}

}  // namespace kairos::plan
