// Prediction over a known command delay (the playout delay, D steps): the
// sim applies the command answering state k over step k + D -> k + D + 1, so
// the pilot is handed the state predicted at step k + D and the time
// (k + D) dt. Pure (no DDS, clocks or threads).
//
// Model-free in the controller's sense: the SMC still sees no m and no J.
// The predictor rolls the measured state forward through the commands this
// agent already sent and the sim applies meanwhile (its own history: the
// newest command answering a state <= j - D is the one applied at step j,
// exactly the sim's playout rule), with input gains it identifies online
// from its own measured response:
//   body rates:  d omega_j / dt = b_j tau_j + c_j          (per body axis)
//   velocity:    d v / dt       = b_T T z_b + c             (c: gravity, wind)
// by recursive least squares with forgetting over consecutive measured
// states. Until the gains are identified (b = 0) it is the plain kinematic
// prediction at constant velocity and body rates.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <deque>
#include <utility>

#include "kairos/core/state.hpp"

namespace kairos::agent_node {

class DelayPredictor {
 public:
  /// delay_steps >= 1; dt_s > 0 (the scenario's step).
  DelayPredictor(std::uint64_t delay_steps, double dt_s);

  /// Feeds the measured state of step k (steps increase; gaps allowed) and
  /// returns the state predicted at step k + D.
  core::VehicleState predict(std::uint64_t k, const core::VehicleState& measured);
  /// The command answering state k (applied from step k + D on).
  void sent(std::uint64_t k, const core::Command& c);

  /// Identified gains (for tests and logs): b of each body axis [rad/s^2 per N m], b_T [m/s^2 per N].
  Eigen::Vector3d rate_gain() const;
  double thrust_gain() const { return th_.theta[0]; }

 private:
  struct Rls2 {  // y = b x + c
    Eigen::Vector2d theta = Eigen::Vector2d::Zero();
    Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
  };
  struct Rls4 {  // a = b_T (T z_b) + c, one axis at a time
    Eigen::Vector4d theta = Eigen::Vector4d::Zero();
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  };
  /// The command the sim applies over step j (zero before the first one).
  core::Command applied(std::uint64_t j) const;
  void identify(std::uint64_t k, const core::VehicleState& x);

  std::uint64_t d_;
  double dt_;
  double lambda_;
  std::deque<std::pair<std::uint64_t, core::Command>> sent_;  // ascending answer step
  bool has_prev_ = false;
  std::uint64_t prev_k_ = 0;
  core::VehicleState prev_{};
  Rls2 rot_[3];
  Rls4 th_;
};

}  // namespace kairos::agent_node
