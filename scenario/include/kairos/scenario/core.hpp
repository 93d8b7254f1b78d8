// Scenario files (scenarios/*.yaml), the part every process reads: the run
// (dt, duration, seed, logging), the mission, the vehicles' initial
// conditions and the success criteria, and what is derived from them (initial states, plans, steps).
//
// Each process loads its own view of a file and links only that view:
//   core.hpp      Core           the planner
//   sim.hpp       SimScenario    kairos-sim: Core + plant
//   agent.hpp     AgentScenario  kairos-agent: Core + controller
//   scenario.hpp  Scenario       the in-process runner: everything
// A view checks its own sections and the core ones; the sections of the other
// views are accepted unread (the launcher, which reads all, rejects them).
// Every mistake in a file is reported as one line naming the file, the key
// and the fix; unknown keys are errors (with the closest valid key).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "kairos/core/state.hpp"
#include "kairos/plan/catch_replanner.hpp"
#include "kairos/plan/mission.hpp"
#include "kairos/record/recorder.hpp"

namespace kairos::scenario {

/// A bad scenario file or a bad request against it (exit code 3).
class ScenarioError : public std::runtime_error {
 public:
  /// Control characters (quoted from the file) become spaces: one line.
  explicit ScenarioError(const std::string& what);
};

/// One vehicle's initial condition as written in the file.
struct InitialCondition {
  Eigen::Vector3d position_w_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_w_mps = Eigen::Vector3d::Zero();
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
  Eigen::Vector3d rates_b_radps = Eigen::Vector3d::Zero();
};

/// How initial conditions are drawn when more vehicles are asked for than
/// the file lists (seeded, so a run is reproducible).
struct SpawnSpec {
  double ring_gap_min_m = 1.0;   ///< radial distance outside the contact ring, min [m]
  double ring_gap_max_m = 3.0;   ///< ... and max [m]
  double altitude_jitter_m = 0.5;
  double tilt_max_deg = 15.0;
  double yaw_max_deg = 120.0;
  double rate_max_radps = 0.5;
};

enum class MissionType { kCatch, kTrack };

/// The catch's target motion (section `target`, catch missions only). The
/// sim moves it (world/target.hpp) and publishes noisy fixes; the planner
/// estimates it and re-plans (section mission.replan).
struct TargetSpec {
  enum class Motion { kStill, kDrift, kPath };
  Motion motion = Motion::kStill;
  Eigen::Vector3d velocity_w_mps = Eigen::Vector3d::Zero();  ///< drift: mean velocity [m/s]
  double gust_psd_m2ps3 = 0.0;  ///< drift: velocity random walk, white acceleration PSD [m^2/s^3]
  std::uint64_t seed = 1;       ///< gusts and fix noise
  struct Waypoint {
    double t_s = 0.0;
    Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  };
  std::vector<Waypoint> path;   ///< path: times increasing
  double fix_stddev_m = 0.0;    ///< measurement noise per axis [m]
  double fix_rate_hz = 50.0;    ///< fixes per simulated second
  bool moving() const { return motion != Motion::kStill; }
};

/// Re-planning of a running catch (section mission.replan): every
/// 1/rate_hz from t0 until freeze_s before t_b, and on every team change.
struct ReplanSpec {
  double rate_hz = 0.0;   ///< 0: never on a timer (team changes still re-plan)
  double freeze_s = 0.5;  ///< no timed re-plan within this of t_b [s]
};

/// A scripted fault (section `faults`): vehicle `vehicle` lost at lost_at_s
/// (motors stopped, agent gone); the planner re-plans for the others.
struct Fault {
  std::uint32_t vehicle = 0;
  double lost_at_s = 0.0;
};

/// A vehicle joining the catch late (section `joins`): until at_s it hovers
/// at its start pose with its own pilot (plan::standby_plan: holding its
/// start point, out of the team: no contact point, not in the ring); at at_s
/// the planner takes it in, re-spaces the ring for the vehicles present and
/// re-assigns them from where they are. A joiner that cannot reach its slot
/// by t_b within mission.replan.accel_max_mps2 is reported late and given the
/// earliest meeting it can make. at_s is in (t0, t_b): at t0 a vehicle is
/// simply in the team, after t_b the catch is over.
struct Join {
  std::uint32_t vehicle = 0;
  double at_s = 0.0;
};

/// The sections every view reads: sim, mission, vehicles, agents, spawn, success.
struct Core {
  std::string name;        ///< file stem, e.g. "catch"
  std::string path;
  std::string description;
  // sim
  double dt_s = 1e-3;
  double duration_s = 10.0;
  std::uint64_t seed = 1;
  double log_hz = 1000.0;  ///< trajectory.csv rows per simulated second
  // mission
  MissionType mission = MissionType::kCatch;
  plan::CatchMission catch_mission;
  TargetSpec target;
  ReplanSpec replan;
  std::vector<Fault> faults;
  std::vector<Join> joins;
  plan::TrackMission track_mission;
  std::vector<InitialCondition> vehicles;
  SpawnSpec spawn;
  std::size_t default_agents = 1;
  record::SuccessCriteria success;

  double t_b_s() const;
  /// Steps between two target fixes / two timed re-plans (0: no timed re-plan).
  std::uint64_t fix_every_steps() const;
  std::uint64_t replan_every_steps() const;
  /// True when the planner keeps planning after t0 (moving target, faults or joins).
  bool replans() const;
};

/// Loads and validates the core sections of a scenario file. Throws ScenarioError.
Core load_core(const std::string& path);
/// Same, from YAML text (the name is used in messages).
Core parse_core(const std::string& yaml_text, const std::string& name);

/// Initial states for n vehicles: the listed ones when n <= their number,
/// otherwise n drawn from the spawn annulus with the given seed.
std::vector<core::VehicleState> initial_states(const Core& s, std::size_t n, std::uint64_t seed);

/// The faults that apply to a run of n vehicles; throws ScenarioError when one
/// names a vehicle >= n.
std::vector<Fault> faults_for(const Core& s, std::size_t n);

/// The joins that apply to a run of n vehicles; throws ScenarioError when one
/// names a vehicle >= n or when every vehicle would join late.
std::vector<Join> joins_for(const Core& s, std::size_t n);
/// Their vehicle ids.
std::vector<std::uint32_t> joining_ids(const Core& s, std::size_t n);

/// Plans for n vehicles starting from `initial` (catch: ring + CAPT
/// assignment for the vehicles flying from t0; joiners plan::standby_plan).
plan::PlanResult make_plans(const Core& s, const std::vector<core::VehicleState>& initial);

/// The running catch's planner configuration (the in-process runner and
/// kairos-planner both build their CatchReplanner from this). The estimator
/// assumes the scenario's own gust density and fix noise (floored: the filter
/// needs both > 0).
plan::ReplannerConfig replanner_config(const Core& s);

/// Last step index of a run: duration / dt (every process computes it so).
std::uint64_t last_step(const Core& s);
/// The step a time of the run falls on (the nearest): a fault's lost_at_s, a
/// join's at_s, t_b. Every process converts these times with this one rule.
std::uint64_t step_at(const Core& s, double t_s);
/// trajectory.csv decimation: every n-th step. `log_hz` > 0 is the user's
/// rate; otherwise the scenario's, thinned to 100 Hz above 16 vehicles and to
/// 2 Hz above 100, so that a large swarm's run directory stays small.
std::uint64_t log_every(const Core& s, double log_hz, std::size_t agents);

}  // namespace kairos::scenario
