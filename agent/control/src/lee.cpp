#include "kairos/control/lee.hpp"

#include <algorithm>
#include <cmath>

namespace kairos::control {

namespace {
Eigen::Vector3d vee(const Eigen::Matrix3d& m) {  // of the antisymmetric part
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}
Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}
}  // namespace

AttitudeError lee_attitude_error(const Eigen::Matrix3d& r_d, const Eigen::Matrix3d& r) {
  const Eigen::Matrix3d rdt_r = r_d.transpose() * r;
  // (10): 1/2 vee(R_d^T R - R^T R_d); vee() already halves the antisymmetric part.
  return {vee(rdt_r), 0.5 * (3.0 - rdt_r.trace())};
}

LeeController::LeeController(const LeeParams& params) : params_(params) {}

void LeeController::reset() { st_ = LeeState{}; }

core::Command LeeController::update(double /*t*/, double dt, const core::VehicleState& x, const Reference& ref) {
  const LeeParams& p = params_;
  const double m = p.mass_kg;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d R = x.q_wb.normalized().toRotationMatrix();
  const Eigen::Vector3d& W = x.omega_b;

  // Translational errors (6), (7) and the desired force (15) with the integral.
  st_.e_x = x.p_w - ref.p_w;
  st_.e_v = x.v_w - ref.v_w;
  const Eigen::Vector3d f_d = -p.kx.cwiseProduct(st_.e_x) - p.kv.cwiseProduct(st_.e_v) - p.ki.cwiseProduct(st_.e_i) +
                              m * (p.gravity_mps2 * e3 + ref.a_w);
  st_.f_d = f_d;
  const double f_raw = f_d.dot(R * e3);
  st_.thrust_n = std::clamp(f_raw, 0.0, p.thrust_max_n);
  st_.thrust_saturated = f_raw > p.thrust_max_n || f_raw < 0.0;
  // Conditional integration: not while the thrust is at the envelope.
  if (!st_.thrust_saturated) {
    st_.e_i += st_.e_x * dt;
    st_.e_i = st_.e_i.cwiseMax(-p.integral_max_ms).cwiseMin(p.integral_max_ms);
  }

  // Desired frame from F_d and the heading b1c (held when F_d vanishes or is
  // parallel to b1c, where b3d or b2d is undefined).
  const double fn = f_d.norm();
  const Eigen::Vector3d b1c(std::cos(ref.yaw_rad), std::sin(ref.yaw_rad), 0.0);
  Eigen::Matrix3d& Rd = st_.r_d;
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();
  if (fn > 1e-6) {
    const Eigen::Vector3d b3 = f_d / fn;
    const Eigen::Vector3d c = b3.cross(b1c);
    const double cn = c.norm();
    if (cn > 1e-6) {
      const Eigen::Vector3d b2 = c / cn;
      const Eigen::Vector3d b1 = b2.cross(b3);
      Rd.col(0) = b1;
      Rd.col(1) = b2;
      Rd.col(2) = b3;
      // R_d' from F_d' (departure: no -k_v e_a term, see lee.hpp); b1c is constant.
      const Eigen::Vector3d f_d_dot = m * ref.j_w - p.kx.cwiseProduct(st_.e_v) - p.ki.cwiseProduct(st_.e_x);
      const Eigen::Vector3d b3_dot = (f_d_dot - b3 * b3.dot(f_d_dot)) / fn;
      const Eigen::Vector3d c_dot = b3_dot.cross(b1c);
      const Eigen::Vector3d b2_dot = (c_dot - b2 * b2.dot(c_dot)) / cn;
      const Eigen::Vector3d b1_dot = b2_dot.cross(b3) + b2.cross(b3_dot);
      Eigen::Matrix3d rd_dot;
      rd_dot.col(0) = b1_dot;
      rd_dot.col(1) = b2_dot;
      rd_dot.col(2) = b3_dot;
      omega_d = vee(Rd.transpose() * rd_dot);  // hat(W_d) = R_d^T R_d'
      const double wn = omega_d.norm();
      if (wn > p.omega_d_max) omega_d *= p.omega_d_max / wn;
    }
  }
  st_.omega_d = omega_d;

  // Attitude errors (10), (11) and the moment (16) with W_d' = 0.
  const AttitudeError ae = lee_attitude_error(Rd, R);
  st_.e_r = ae.e_r;
  st_.psi = ae.psi;
  const Eigen::Vector3d w_d_body = R.transpose() * Rd * omega_d;  // R^T R_d W_d
  st_.e_w = W - w_d_body;
  const Eigen::Matrix3d& J = p.inertia_kgm2;
  Eigen::Vector3d M = -p.kr.cwiseProduct(st_.e_r) - p.kw.cwiseProduct(st_.e_w) + W.cross(J * W) -
                      J * (hat(W) * w_d_body);
  st_.torque_saturated = false;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(M[i]) > p.torque_max_nm[i]) {
      M[i] = std::copysign(p.torque_max_nm[i], M[i]);
      st_.torque_saturated = true;
    }
  }
  st_.torque = M;
  st_.saturated = st_.thrust_saturated || st_.torque_saturated;

  core::Command cmd;
  cmd.thrust_n = st_.thrust_n;
  cmd.torque_b = M;
  return cmd;
}

}  // namespace kairos::control
