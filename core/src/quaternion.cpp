#include "kairos/core/quaternion.hpp"

#include <cmath>

namespace kairos::core {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond quat_from_wxyz(const std::array<double, 4>& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

std::array<double, 4> quat_to_wxyz(const Eigen::Quaterniond& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

Eigen::Quaterniond hamilton(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double w = a.w() * b.w() - a.x() * b.x() - a.y() * b.y() - a.z() * b.z();
  const double x = a.w() * b.x() + a.x() * b.w() + a.y() * b.z() - a.z() * b.y();
  const double y = a.w() * b.y() - a.x() * b.z() + a.y() * b.w() + a.z() * b.x();
  const double z = a.w() * b.z() + a.x() * b.y() - a.y() * b.x() + a.z() * b.w();
  return Eigen::Quaterniond(w, x, y, z);
}

Eigen::Vector4d quat_derivative_wxyz(const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
  // Eq. (8): q0' = -1/2 q^T w ; q' = 1/2 (q0 I + q^x) w.
  Eigen::Vector4d d;
  d[0] = -0.5 * (q.x() * w.x() + q.y() * w.y() + q.z() * w.z());
  d[1] = 0.5 * (q.w() * w.x() + q.y() * w.z() - q.z() * w.y());
  d[2] = 0.5 * (q.w() * w.y() + q.z() * w.x() - q.x() * w.z());
  d[3] = 0.5 * (q.w() * w.z() + q.x() * w.y() - q.y() * w.x());
  return d;
}

Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotvec) {
  const double angle = rotvec.norm();
  if (angle < 1e-12) {
    Eigen::Quaterniond q(1.0, 0.5 * rotvec.x(), 0.5 * rotvec.y(), 0.5 * rotvec.z());
    return q.normalized();
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * rotvec.x(), s * rotvec.y(), s * rotvec.z());
}

Eigen::Vector3d quat_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.w() < 0.0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const Eigen::Vector3d v = q.vec();
  const double sn = v.norm();
  if (sn < 1e-12) return 2.0 * v;
  const double angle = 2.0 * std::atan2(sn, q.w());
  return v * (angle / sn);
}

double attitude_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::fabs(a.coeffs().dot(b.coeffs()));
  return 2.0 * std::acos(std::min(1.0, d));
}

Eigen::Quaterniond sign_continuous(const Eigen::Quaterniond& q, const Eigen::Quaterniond& reference) {
  return q.coeffs().dot(reference.coeffs()) < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

Eigen::Quaterniond shortest_arc(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const double c = from.dot(to);
  Eigen::Vector3d axis = from.cross(to);
  if (c < -1.0 + 1e-12) {
    // Antiparallel: rotate pi about any axis perpendicular to `from`.
    axis = from.cross(Eigen::Vector3d::UnitX());
    if (axis.squaredNorm() < 1e-6) axis = from.cross(Eigen::Vector3d::UnitY());
    axis.normalize();
    return Eigen::Quaterniond(0.0, axis.x(), axis.y(), axis.z());
  }
  // Half-angle formula: q = (1 + c, from x to) normalised.
  Eigen::Quaterniond q(1.0 + c, axis.x(), axis.y(), axis.z());
  return q.normalized();
}

Eigen::Quaterniond quat_from_rpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

}  // namespace kairos::core
