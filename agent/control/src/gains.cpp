// Tuned gain sets. The closed-loop tests (tests/unit/test_closed_loop_missions.cpp)
// fly them on the RigidBody plant (m = 0.5 kg, non-diagonal J, x0.7..x1.3)
// and check the figures quoted beside each value. The controller never sees
// m or J: only the gains below.
#include "kairos/control/controller.hpp"

namespace kairos::control {

ControllerParams catch_gains() {
  ControllerParams p;
  // Position (41)-(51). Inside the boundary layer the loop is a PID on S:
  // u = -Kd (S + gamma/phi int S), closed-loop poles near 10-20 rad/s for
  // m = 0.35..0.65 kg; Kd gamma = 75 N/s lets sigma lift the weight (gravity
  // is not modelled) within ~0.1 s after t0.
  p.position.kd = Eigen::Vector3d(15.0, 15.0, 15.0);    // [N s/m]
  p.position.alpha = Eigen::Vector3d(8.0, 8.0, 8.0);    // [1/s] (after the TBG windows)
  p.position.gamma = Eigen::Vector3d(5.0, 5.0, 5.0);    // [m/s^2]
  p.position.k = 10.0;                                  // [1/s]
  p.position.switching = Switching::kSaturation;
  p.position.phi = 0.5;                                 // [m/s]
  // z(t_b)/z(t0) = (delta/(1+delta))^(1+eps) = 5e-4: from 2-3 m the TBG
  // itself leaves 1-1.5 mm. delta = 1e-4 (4e-5, ~0.1 mm) raises the peak
  // rho(t) near t_b enough that the real-time catch with 1-10 steps of
  // command age diverged (bench/FINDINGS.md, 2026-12-17).
  p.position.tbg_delta = 1e-3;
  p.position.tbg_epsilon = 0.1;
  // Attitude (4)-(23): q_e bandwidth ~alpha/2 = 25 rad/s, 3-5x the position
  // loop; Kd / J ~ 130 1/s (dt Kd / J = 0.13 at 1 kHz).
  p.attitude.kd = Eigen::Vector3d(0.8, 0.8, 0.8);       // [N m s/rad]
  p.attitude.alpha = 50.0;                              // [1/s]
  p.attitude.gamma = Eigen::Vector3d(20.0, 20.0, 20.0); // [rad/s^2]
  p.attitude.k = 20.0;                                  // [1/s]
  p.attitude.switching = Switching::kSaturation;
  p.attitude.phi = 1.0;                                 // [rad/s]
  p.attitude.tbg_s = 0.5;                               // [s]
  p.attitude.tbg_delta = 1e-3;
  p.attitude.tbg_epsilon = 0.1;
  // u filter: the position loop crosses over near Kd/m (30 rad/s at 0.5 kg,
  // 43 rad/s at 0.35 kg); the filter's phase lag there, added to the
  // attitude loop's, must leave margin on the lightest airframe: at 10 Hz
  // (65 deg of lag at 43 rad/s) every 0.35 kg vehicle diverged, at 20 Hz
  // (35 deg) none does. 20 Hz still rejects the 1 mm / 5 mm/s noise.
  p.u_filter_hz = 20.0;
  p.u_filter_zeta = 0.8;
  p.direction_from_filtered_u = true;
  p.desired.tilt_rate_max = 20.0;
  p.desired.thrust_full_n = 1.0;
  return p;
}

ControllerParams aggressive_gains() {
  ControllerParams p = catch_gains();
  // Loops at 4.2 rad/s need ~9 N of centripetal force turning at 4.2 rad/s
  // without acceleration feed-forward: the position loop is twice as stiff
  // (|e| ~ 1 cm needs |Kd (s + alpha)(s + gamma/phi)| ~ 3000 N/m at s = 4.2j).
  p.position.kd = Eigen::Vector3d(30.0, 30.0, 30.0);
  p.position.alpha = Eigen::Vector3d(15.0, 15.0, 15.0);
  p.position.gamma = Eigen::Vector3d(7.5, 7.5, 7.5);
  p.position.phi = 0.5;
  // Attitude about 2x faster than the catch set.
  p.attitude.kd = Eigen::Vector3d(1.8, 1.8, 1.8);
  p.attitude.alpha = 100.0;
  p.attitude.gamma = Eigen::Vector3d(30.0, 30.0, 30.0);
  p.attitude.phi = 1.0;
  p.position.tbg_delta = 1e-3;  // the loops' figures are tuned on it
  p.u_filter_hz = 20.0;
  // Full tilt rate / feed-forward only from 3 N (the smallest |u| of the
  // loops, at the top, is m (17.6 - 9.81) = 3.9 N): keeps the stiffer
  // attitude loop quiet at take-off, where u's direction is still settling.
  p.desired.thrust_full_n = 3.0;
  return p;
}

}  // namespace kairos::control
