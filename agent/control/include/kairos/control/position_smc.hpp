// Model-free position sliding-mode controller, paper eqs (41)-(51), in ENU,
// with the position time base generator (alpha_bar -> rho(t), rho0 = 1 + eps)
// over the TBG window of the active plan phase.
//
// Plant (kairos ENU form of (1)/(42)): m xi'' = u - m g e_z + F, u = T R e_z.
//   xi_e   = xi - xi_d,  xi_e' = xi' - xi_d'
//   S      = xi_e' + alpha xi_e            (48)   alpha -> rho(t) I in the TBG window
//   S_d    = S(t0) e^{-k (t - t0)}         (49)   t0 = start of each phase (t2 undefined in the paper)
//   S_q    = S - S_d                       (47)
//   sigma' = sw(S_q)                       (46)
//   S_r    = S_q + gamma sigma             (50)   (xi_r' = xi_d' - alpha xi_e + S_d - gamma sigma, (45))
//   u      = -K_d S_r                      (51), sign flipped for ENU (paper: u = K_d S_r, z down)
// No m, no g, no acceleration feed-forward: sigma carries the gravity
// compensation, which is why sigma is kept across phases.
//
// Convention of agent/control: kairos/core/state.hpp (ENU, Hamilton, scalar
// first, q body -> world, omega in body frame).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "kairos/control/switching.hpp"
#include "kairos/control/tbg.hpp"

namespace kairos::control {

/// What the position loop tracks at time t.
struct Reference {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();  ///< xi_d [m], world
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();  ///< xi_d' [m/s], world
  /// xi_d'' [m/s^2] and xi_d''' [m/s^3], world: for the model-based Lee
  /// controller's feed-forward; the SMC never reads them (model-free).
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d j_w = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;                           ///< heading reference for q_d [rad]
  std::uint32_t phase = 0;     ///< index of the active plan phase; a change starts a new TBG window
  double phase_start_s = 0.0;  ///< t0 of the active phase's position TBG [s]
  double tbg_end_s = 0.0;      ///< t_b of the active phase's position TBG [s]; <= phase_start_s: no TBG
};

/// Defaults = catch_gains().position (tuned on the 0.5 kg plant, x0.7..x1.3).
struct PositionSmcParams {
  /// K_bar_d of (51), diagonal [N s/m], > 0: force per unit of S_r.
  Eigen::Vector3d kd = Eigen::Vector3d(15.0, 15.0, 15.0);
  /// alpha_bar of (48) outside TBG windows [1/s], > 0.
  Eigen::Vector3d alpha = Eigen::Vector3d(8.0, 8.0, 8.0);
  /// gamma_bar of (45)/(50), diagonal [m/s^2], > 0: K_d gamma is the largest
  /// rate [N/s] at which the sliding integral can move u (gravity at t0!).
  Eigen::Vector3d gamma = Eigen::Vector3d(5.0, 5.0, 5.0);
  /// k_bar of (49) [1/s], > 0.
  double k = 10.0;
  /// Switching function of (46); phi [m/s] is the boundary layer (sat only).
  Switching switching = Switching::kSaturation;
  double phi = 0.5;
  /// Position TBG delta, eps of (63) [-] (rho0 = 1 + eps).
  double tbg_delta = 1e-3;
  double tbg_epsilon = 0.1;
  /// Practical zero of S_d (20) [m/s]: eps_ref = 20 m/s (span of a +-10 m/s
  /// velocity estimate) over b = 16 bits: 3.05e-4 m/s.
  double zero_p = 20.0 / 65536.0;
  /// Safety envelope (DEPARTURE, not in the paper): largest |u| [N] the loop
  /// commands, > 0, range ~1.5-4x the hover thrust m g of the airframe.
  /// Default 20 N: 4x the hover thrust of the nominal 0.5 kg vehicle (the
  /// thrust limit of dynamics::AirframeParams). Above it u is scaled onto the
  /// sphere |u| = u_max_n and the sliding integral sigma (46) is not advanced
  /// on the axes where that step's increment drives |S_r| outward
  /// (conditional-integration anti-windup).
  double u_max_n = 20.0;
};

struct PositionSmcState {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();      ///< xi_e [m]
  Eigen::Vector3d e_dot = Eigen::Vector3d::Zero();  ///< xi_e' [m/s]
  Eigen::Vector3d s = Eigen::Vector3d::Zero();      ///< S (48)
  Eigen::Vector3d s_d = Eigen::Vector3d::Zero();    ///< S_d (49)
  Eigen::Vector3d s_q = Eigen::Vector3d::Zero();    ///< S_q (47)
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  ///< sigma (46) [s]
  Eigen::Vector3d sw = Eigen::Vector3d::Zero();     ///< sw(S_q) of this step (= sigma')
  Eigen::Vector3d u = Eigen::Vector3d::Zero();      ///< u (51) [N]
  double rho = 0.0;   ///< rho(t) this step (0 outside the TBG)
  bool saturated = false;  ///< |u| was capped to u_max_n this step
  bool in_tbg = false;
  bool s_d_zero = false;
  std::uint32_t phase = 0;
};

class PositionSmc {
 public:
  explicit PositionSmc(const PositionSmcParams& params = {});
  void set_params(const PositionSmcParams& params) { params_ = params; }
  const PositionSmcParams& params() const { return params_; }
  void reset();

  /// One step: measured position p_w [m] and velocity v_w [m/s] at time t [s],
  /// step dt [s]. Returns u = T R e_z [N] (world).
  Eigen::Vector3d update(double t, double dt, const Eigen::Vector3d& p_w, const Eigen::Vector3d& v_w,
                         const Reference& ref);

  const PositionSmcState& state() const { return st_; }
  const Tbg& tbg() const { return tbg_; }

 private:
  PositionSmcParams params_;
  PositionSmcState st_;
  Tbg tbg_;
  bool started_ = false;
  double decay_dt_ = -1.0, decay_ = 1.0;
};

}  // namespace kairos::control
