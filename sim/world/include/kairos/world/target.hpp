// The catch's target (the balloon) as the sim moves it: still, drifting at a
// constant velocity with a seeded random walk of that velocity (gusts), or
// along a scripted path; and its position fixes, noisy, at a fixed rate.
// Pure (no clocks, threads or I/O); stepped by World with the vehicles, so
// the in-process runner and kairos-sim move it identically, bit for bit.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "kairos/dynamics/sensor_noise.hpp"

namespace kairos::world {

struct TargetWaypoint {
  double t_s = 0.0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
};

struct TargetConfig {
  bool enabled = false;  ///< false: no target is simulated (no fixes)
  Eigen::Vector3d start_w = Eigen::Vector3d::Zero();        ///< position at t = 0 (drift) [m]
  Eigen::Vector3d velocity_w_mps = Eigen::Vector3d::Zero(); ///< mean drift velocity [m/s]
  /// Random walk of the velocity: white acceleration of this spectral density
  /// per axis [m^2/s^3] (the velocity wanders by sqrt(q t)); 0: constant drift.
  double gust_psd_m2ps3 = 0.0;
  /// Non-empty: the target follows these waypoints (piecewise linear in time,
  /// held before the first and after the last); start/velocity/gust unused.
  std::vector<TargetWaypoint> path;
  double fix_stddev_m = 0.0;         ///< white noise on each axis of a fix [m]
  std::uint64_t fix_every_steps = 1;  ///< a fix at every step k with k % this == 0
  std::uint64_t seed = 1;
};

class Target {
 public:
  Target(const TargetConfig& config, double dt_s);

  bool enabled() const { return config_.enabled; }
  const Eigen::Vector3d& position() const { return p_; }  ///< true position at the current step
  const Eigen::Vector3d& velocity() const { return v_; }
  /// Integrates from step k to k + 1 (t = k dt).
  void step(std::uint64_t k);
  /// The fix of step k (noise drawn here, once): empty unless k is a fix step.
  std::optional<Eigen::Vector3d> fix(std::uint64_t k);

 private:
  Eigen::Vector3d path_at(double t) const;

  TargetConfig config_;
  double dt_;
  Eigen::Vector3d p_, v_;
  dynamics::NormalRng gust_rng_, fix_rng_;
};

}  // namespace kairos::world
