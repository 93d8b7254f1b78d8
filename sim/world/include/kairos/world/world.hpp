// The sim's world: every airframe, its disturbance and its sensors, stepped
// together with one fixed step. Pure (no clocks, threads or I/O), shared by
// the in-process runner and the kairos-sim process so that both produce the
// same numbers, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "kairos/core/state.hpp"
#include "kairos/dynamics/airframe.hpp"
#include "kairos/dynamics/sensor_noise.hpp"
#include "kairos/world/target.hpp"

namespace kairos::world {

struct VehicleSetup {
  dynamics::AirframeParams airframe;
  core::VehicleState initial;
};

struct WorldConfig {
  double dt_s = 1e-3;
  std::uint64_t seed = 1;
  dynamics::DisturbanceParams disturbance;
  dynamics::NoiseParams noise;
  std::vector<VehicleSetup> vehicles;
  TargetConfig target;  ///< the catch's balloon (disabled: none)
  /// Vehicle id of each entry, which seeds its sensor noise (a sharded sim
  /// flies a subset of the swarm: sim/node/src/shard.hpp); empty: 0..n-1.
  std::vector<std::uint32_t> ids;
};

/// Per-vehicle counters of commands the world refused or replaced.
struct CommandCounters {
  std::uint64_t rejected_nonfinite = 0;  ///< NaN/inf commands replaced by the last valid one
  std::uint64_t motors_stopped_steps = 0;  ///< steps flown with motors off (lost agent)
};

class World {
 public:
  explicit World(const WorldConfig& config);

  std::size_t size() const { return bodies_.size(); }
  std::uint64_t step_index() const { return k_; }
  double time_s() const { return static_cast<double>(k_) * dt_; }
  double dt_s() const { return dt_; }

  /// Draws this step's sensor noise (once per step) and returns the measured
  /// states the controllers see at step k.
  const std::vector<core::VehicleState>& measure();
  const std::vector<core::VehicleState>& measured() const { return measured_; }
  const core::VehicleState& truth(std::size_t i) const { return bodies_[i].state(); }
  const dynamics::RigidBody& body(std::size_t i) const { return bodies_[i]; }

  /// Integrates every vehicle from k to k+1 under `commands` (zero-order
  /// hold). A non-finite command is never integrated: the vehicle's last
  /// valid command is held instead and the rejection counted. A vehicle whose
  /// motors are stopped gets zero thrust and torque.
  void step(const std::vector<core::Command>& commands);

  /// The target (true position at step k) and its fix of step k, if k is a
  /// fix step (noise drawn once per fix step: call once per step).
  const Target& target() const { return target_; }
  std::optional<Eigen::Vector3d> measure_target() { return target_.fix(k_); }

  void stop_motors(std::size_t i) { motors_stopped_[i] = 1; }
  bool motors_stopped(std::size_t i) const { return motors_stopped_[i] != 0; }
  const CommandCounters& counters(std::size_t i) const { return counters_[i]; }
  /// The command actually integrated during the last step, per vehicle.
  const std::vector<core::Command>& applied() const { return applied_; }

 private:
  double dt_;
  std::uint64_t k_ = 0;
  std::vector<dynamics::RigidBody> bodies_;
  std::vector<dynamics::SensorNoise> sensors_;
  std::vector<core::VehicleState> measured_;
  std::vector<core::Command> applied_;
  std::vector<char> motors_stopped_;
  std::vector<CommandCounters> counters_;
  Target target_;
};

}  // namespace kairos::world
