// Thrust and desired attitude from the virtual control u = T R e_z, paper
// section III-C, eqs (54)-(61), redone so that it survives aerobatic loops.
//
// Convention: Hamilton, scalar first, q_d maps desired body -> world, omega_d
// in the DESIRED body frame [rad/s]; ENU world, FLU body (core/state.hpp).
//
//   T_d = |u|, b3 = R_d e_z = u / |u|                                 (54)
//
// DEPARTURE from (55)-(58): Euler angles cannot represent inverted thrust
// (arctan(u1/u3) folds u3 < 0) and are singular at roll +-90 deg; a frame
// built from b3 and a fixed heading is singular whenever b3 is parallel to
// that heading (x-z loops cross it). Instead the previous desired frame is
// carried along: each step it is rotated by the minimal rotation taking the
// previous b3 onto the new one (no singularity in any vertical plane), then
// the heading is pulled back toward its reference by a rate-limited rotation
// about b3, but only while the frame is reasonably upright (b3_z above
// upright_none, fully from upright_full): the heading of a fixed world axis
// projected on the plane normal to b3 flips by 180 deg through inversion,
// so it is meaningless there.
//   b3'     = (I - b3 b3^T) u' / |u|   (b3 motion rate-limited, tilt_rate_max)
//   omega_d = R_d^T (b3 x b3' + r_psi b3)      r_psi: pull-back rate [rad/s]
// While |u| is practically zero (below thrust_zero_n) b3 is undefined: q_d is
// held and omega_d = 0 (this is the case at t0, where sigma(t0) = 0 gives
// u(t0) = 0).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kairos::control {

struct DesiredAttitudeParams {
  /// |u| [N] below which u is "practically zero" and q_d is held; >= 0.
  /// Default 0.02 N: 0.4 % of the hover thrust of a 0.5 kg vehicle.
  double thrust_zero_n = 0.02;
  /// Largest rate [rad/s] at which the desired thrust direction b3 may turn
  /// (> 0). DEPARTURE (safety net): b3 follows u/|u| by at most this angle
  /// per second, and |b3 x b3'| is capped by it in omega_d. Just after t0,
  /// and whenever |u| is small, the direction of u is mostly sensor noise;
  /// without the cap omega_d = b3 x u'/|u| reaches hundreds of rad/s.
  double tilt_rate_max = 20.0;
  /// |u| [N] from which b3 may turn at the full tilt_rate_max and omega_d
  /// carries the full feed-forward b3 x b3'; below it both scale with
  /// |u| / thrust_full_n (floor 5 %). Default 1 N, 20 % of the hover thrust
  /// of 0.5 kg. Keeps the take-off (u(t0) = 0, noisy direction) torque-quiet.
  double thrust_full_n = 1.0;
  /// Heading pull-back gain [1/s] (rate = gain * sin(heading error)), >= 0.
  double heading_gain = 2.0;
  /// Heading pull-back rate limit [rad/s], >= 0.
  double heading_rate_max = 1.0;
  /// b3_z (cosine of the desired tilt) from which the pull-back is fully on,
  /// and below which it is off (linear in between) [-]; upright_none < upright_full.
  double upright_full = 0.8;   // 37 deg tilt
  double upright_none = 0.5;   // 60 deg tilt
};

struct DesiredAttitudeOutput {
  Eigen::Quaterniond q_d = Eigen::Quaterniond::Identity();  ///< desired body -> world
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();        ///< [rad/s], desired body frame
  double thrust_n = 0.0;                                    ///< T_d = |u| (54) [N]
  double heading_rate = 0.0;                                ///< pull-back rate about b3 [rad/s]
  bool holding = true;                                      ///< q_d held (|u| practically zero)
};

class DesiredAttitude {
 public:
  explicit DesiredAttitude(const DesiredAttitudeParams& params = {});
  void set_params(const DesiredAttitudeParams& params) { params_ = params; }
  /// Forget the carried frame; the next update() starts upright at yaw_ref.
  void reset();
  /// Start from a given desired frame (e.g. to test from an inverted frame).
  void reset_to(const Eigen::Quaterniond& q_d);

  /// u [N] and u' [N/s] (world), heading reference [rad], step dt [s].
  const DesiredAttitudeOutput& update(const Eigen::Vector3d& u, const Eigen::Vector3d& u_dot, double yaw_ref_rad,
                                      double dt);
  const DesiredAttitudeOutput& output() const { return out_; }

 private:
  DesiredAttitudeParams params_;
  DesiredAttitudeOutput out_;
  bool initialized_ = false;
  double yaw_cached_ = 0.0;
  Eigen::Vector3d heading_w_ = Eigen::Vector3d::UnitX();
};

}  // namespace kairos::control
