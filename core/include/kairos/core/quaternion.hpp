// Quaternion helpers. Hamilton product, scalar first (w, x, y, z), q maps
// body -> world; see state.hpp for the full convention. Eigen's operator* on
// quaternions is the Hamilton product, so a (x) b is written a * b.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace kairos::core {

/// Skew-symmetric matrix v^x with v^x w = v x w (paper, below eq. (3)).
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// Quaternion from (w, x, y, z).
Eigen::Quaterniond quat_from_wxyz(const std::array<double, 4>& wxyz);
/// (w, x, y, z) of a quaternion.
std::array<double, 4> quat_to_wxyz(const Eigen::Quaterniond& q);

/// Hamilton product a (x) b, written out component-wise (reference for tests
/// and independent of Eigen's implementation).
Eigen::Quaterniond hamilton(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// Attitude kinematics, paper eq. (8): q' = 1/2 q (x) (0, omega_b).
/// Returned as a 4-vector (w, x, y, z) of derivatives.
Eigen::Vector4d quat_derivative_wxyz(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega_b);

/// exp map: rotation vector [rad] -> unit quaternion.
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotvec);
/// log map: unit quaternion -> rotation vector [rad] with angle in [0, pi]
/// (double cover resolved toward the shorter rotation).
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q);

/// Geodesic angle [rad, 0..pi] between two attitudes, independent of sign.
double attitude_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// The representative of q's double cover nearest to `reference`
/// (q or -q, whichever has a non-negative 4-D dot product with it).
Eigen::Quaterniond sign_continuous(const Eigen::Quaterniond& q, const Eigen::Quaterniond& reference);

/// The minimal rotation taking unit vector `from` onto unit vector `to`
/// (rotation axis from x to). For antiparallel vectors, an axis perpendicular
/// to `from` is chosen deterministically.
Eigen::Quaterniond shortest_arc(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

/// Attitude from roll, pitch, yaw [rad] (intrinsic z-y'-x'', q = Rz Ry Rx).
Eigen::Quaterniond quat_from_rpy(double roll, double pitch, double yaw);

}  // namespace kairos::core
