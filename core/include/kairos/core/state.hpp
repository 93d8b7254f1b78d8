// Kairos shared vocabulary: vehicle state and actuator command.
//
// Conventions (the one place they are written down for the code; README repeats them):
//  * World frame ENU: x east, y north, z up. Gravity is -g e_z.
//    The paper writes z down (m xi'' = -T R e_z + m g e_z); kairos flips z, so
//    m xi'' = T R e_z - m g e_z + F_ext and the paper's u = Kd_bar S_r_bar
//    becomes u = -Kd_bar S_r_bar.
//  * Body frame FLU (x forward, y left, z up); thrust acts along +z body.
//  * Quaternions are Hamilton, scalar first (w, x, y, z) on the wire and in
//    CSV files; q_wb maps body vectors to world vectors (v_w = q_wb v_b).
//    Internally Eigen::Quaterniond (whose coeffs() order is x, y, z, w).
//  * Angular velocity omega_b is expressed in the body frame.
//  * SI units throughout; names carry the frame where it could be ambiguous.
//  * Time belongs to the sim: step k (uint64) and t = k * dt.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

namespace kairos::core {

/// Standard gravity [m/s^2].
inline constexpr double kGravity = 9.81;

/// Rigid-body state of one vehicle (true or measured).
struct VehicleState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();        ///< position of the CoM, world [m]
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();        ///< velocity of the CoM, world [m/s]
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();  ///< attitude, body -> world
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();    ///< angular velocity, body [rad/s]
};

/// What a controller asks of the airframe for one step (zero-order hold).
struct Command {
  double thrust_n = 0.0;                                  ///< collective thrust along +z body [N]
  Eigen::Vector3d torque_b = Eigen::Vector3d::Zero();    ///< body torque [N m]
};

/// True when every number in the command is finite (the sim rejects the rest).
inline bool is_finite(const Command& c) {
  return std::isfinite(c.thrust_n) && c.torque_b.allFinite();
}

}  // namespace kairos::core
