// Estimate of a drifting target (the balloon) from noisy position fixes, and
// its prediction to the meeting time t_b. Pure: times are passed in.
//
// Model: constant velocity driven by white acceleration noise of spectral
// density q [m^2/s^3] on each axis (the "continuous white noise acceleration"
// model), measured in position with white noise of standard deviation r [m].
// The axes are independent and share q and r, so the filter is one 2-state
// Kalman filter [p, v] per axis with the same covariance on every axis.
#pragma once

#include <Eigen/Core>

namespace kairos::plan {

struct TargetEstimatorParams {
  double accel_psd_m2ps3 = 1e-3;  ///< q: white acceleration spectral density [m^2/s^3], > 0 (the velocity wanders sqrt(q t))
  double fix_stddev_m = 0.01;     ///< r: standard deviation of one position fix [m], > 0
  double initial_speed_stddev_mps = 0.5;  ///< prior on the velocity before two fixes [m/s], > 0
};

class TargetEstimator {
 public:
  explicit TargetEstimator(const TargetEstimatorParams& params = {});

  /// Fold in a position fix z_w [m] taken at time t [s]. The first fix sets
  /// the position (velocity prior zero); a fix older than the last one is
  /// ignored (returns false).
  bool update(double t, const Eigen::Vector3d& z_w);

  bool initialised() const { return initialised_; }
  double last_fix_s() const { return t_; }

  /// Predicted position / velocity at time t >= last_fix_s() (constant velocity).
  Eigen::Vector3d position_at(double t) const;
  Eigen::Vector3d velocity() const { return v_; }
  /// Standard deviation of the predicted position on one axis at time t [m].
  double position_stddev_at(double t) const;

 private:
  TargetEstimatorParams params_;
  bool initialised_ = false;
  double t_ = 0.0;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  // Per-axis covariance [[P00, P01], [P01, P11]] (the same on every axis).
  double p00_ = 0.0, p01_ = 0.0, p11_ = 0.0;
};

}  // namespace kairos::plan
