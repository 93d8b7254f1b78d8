// Run recording: trajectory.csv (true and measured state, command, reference,
// per logged step and vehicle) and the figures of metrics.json. The metrics
// are computed from every step (not only logged ones) and from the TRUE state.
#pragma once

#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kairos/core/state.hpp"
#include "kairos/plan/trajectory.hpp"

namespace kairos::record {

inline constexpr double kUnlimited = std::numeric_limits<double>::infinity();

/// What a scenario calls a success (any unset bound is not checked).
struct SuccessCriteria {
  double arrival_error_max_m = kUnlimited;   ///< every e(t_b) <= this
  double arrival_ratio_max = kUnlimited;     ///< every e(t_b)/e(t0) <= this
  double rms_after_tb_max_m = kUnlimited;    ///< every RMS error after the last TBG window
  int min_full_flips = 0;                    ///< every vehicle flips at least this often
  double safety_distance_m = 0.0;            ///< min pairwise distance >= this
};

struct VehicleMetrics {
  std::uint32_t id = 0;
  double initial_error_m = 0.0;          ///< |p(t0) - contact|
  double arrival_error_m = kUnlimited;   ///< |p(t_b) - contact| (true state)
  /// Moving target: |p(t_b) - true contact|, the contact point moved with the
  /// target from where the plan predicted it to where it truly is at t_b.
  double arrival_error_true_m = kUnlimited;
  std::uint32_t plan_revisions = 1;      ///< plan revisions flown (1: the first plan only)
  double replan_latency_max_s = 0.0;     ///< planner input -> agent flying the revision, worst [s]
  bool removed = false;                  ///< taken out by a scenario fault: not judged, not in the separation
  double joined_at_s = -1.0;             ///< joined the team late at this time (scenario joins); -1: from the start
  bool late = false;                     ///< its meeting was moved after t_b (out of reach within the envelope)
  double meeting_t_s = 0.0;              ///< when arrival_error_m is taken: t_b, or its later meeting
  double arrival_attitude_error_deg = kUnlimited;  ///< angle to level attitude with yaw_ref at t_b
  double rms_error_after_tb_m = 0.0;     ///< after the last TBG window
  double max_error_after_tb_m = 0.0;
  double thrust_min_n = kUnlimited, thrust_max_n = -kUnlimited;
  double max_tilt_deg = 0.0;
  int full_flips = 0;                    ///< full turns of the thrust axis through inverted flight
  double takeoff_drop_m = 0.0;           ///< deepest fall below the start height in the first second
  bool diverged = false;
  // Filled by the distributed sim (zero in process):
  std::uint64_t late_commands = 0, missing_commands = 0, rejected_commands = 0;
  std::uint64_t foreign_commands = 0;  ///< distributed: command samples from a writer that is not the vehicle's agent
  std::uint64_t states_published = 0;  ///< distributed: state samples the sim wrote to this vehicle (re-sends included)
  bool lost = false;
  std::string lost_reason;
  double lost_at_s = -1.0;
};

/// Percentiles of a command age distribution [steps] (real-time runs).
struct CommandAge {
  double p50_steps = 0.0, p99_steps = 0.0, max_steps = 0.0;
};

/// Figures of the distributed sim's transport (absent in process).
struct TransportMetrics {
  double time_to_start_s = 0.0;  ///< sim start until every agent matched, planned and flying
  double command_rtt_p50_us = 0.0, command_rtt_p99_us = 0.0, command_rtt_max_us = 0.0;  ///< state written -> command received
  struct Realtime {
    double rate = 1.0;             ///< sim seconds per wall second
    std::uint64_t overruns = 0;    ///< ticks started more than one period late
    double slip_s = 0.0;           ///< how far the wall-clock origin moved (CPU starvation)
    CommandAge age;                ///< every vehicle's command ages together
    std::vector<CommandAge> vehicle_age;         ///< per vehicle (index = id)
    std::map<std::size_t, std::uint64_t> age_histogram;  ///< age [steps] -> count (non-zero bins; the last bin means ">=")
  };
  std::optional<Realtime> realtime;  ///< real-time runs only
};

struct RunMetrics {
  std::vector<VehicleMetrics> vehicles;
  double min_separation_m = kUnlimited;
  double min_separation_t_s = 0.0;
  double sim_s = 0.0;
  std::uint64_t steps = 0;
  bool target_moving = false;            ///< a moving target was tracked (the fields below are set)
  double target_estimate_error_m = kUnlimited;  ///< |predicted - true target| at t_b, last revision
  std::uint32_t plan_revisions = 1;      ///< revisions the planner made
  std::optional<TransportMetrics> transport;  ///< set by the distributed sim
};

struct RecorderOptions {
  std::string csv_path;           ///< empty: no CSV
  /// Non-empty: every step's true positions, as raw doubles p_x p_y p_z per
  /// vehicle (in plan order) per step, bit-exact. A sharded sim writes it so
  /// that the launcher computes the swarm's min separation (pairs across
  /// shards) exactly as one sim does (launch/src/shards.hpp).
  std::string positions_path;
  std::uint64_t log_every = 1;    ///< write every n-th step
  double dt_s = 1e-3;
};

class Recorder {
 public:
  Recorder(std::vector<plan::VehiclePlan> plans, const RecorderOptions& options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Step k (t = k dt): the true state the plant was in, what the sensors
  /// reported, and the command the controllers answered with.
  void record(std::uint64_t k, const std::vector<core::VehicleState>& truth,
              const std::vector<core::VehicleState>& measured, const std::vector<core::Command>& commands);
  /// A moving target: from now on the arrival is also judged against the
  /// target's true position (target_at), the plans' contact points having
  /// been made around planned_target_w.
  void follow_target(const Eigen::Vector3d& planned_target_w);
  /// The target's true position at step k (call before record(k)).
  void target_at(const Eigen::Vector3d& true_w) { target_true_ = true_w; }
  /// Vehicle i flies a new revision (made around planned_target_w), switched
  /// to latency_s after the planner's input.
  void revise(std::size_t i, plan::VehiclePlan plan, const Eigen::Vector3d& planned_target_w, double latency_s);
  /// Vehicle i is taken out of the mission (a scenario fault).
  void remove(std::size_t i) { metrics_.vehicles[i].removed = true; }
  /// Vehicle i joins the team at t_s (a scenario join).
  void join(std::size_t i, double t_s) { metrics_.vehicles[i].joined_at_s = t_s; }
  /// Vehicle i's revision moved its meeting after t_b (late) or not.
  void set_late(std::size_t i, bool late) { metrics_.vehicles[i].late = late; }

  /// Flushes the CSV (call on shutdown paths too: no produced data is lost).
  void flush();

  const RunMetrics& metrics() const { return metrics_; }
  RunMetrics& metrics() { return metrics_; }
  /// Final figures (RMS from the running sums).
  RunMetrics finish();

 private:
  struct Acc {
    double sum_sq_after = 0.0;
    std::uint64_t n_after = 0;
    // Flip detector (see full_flips in recorder.cpp).
    bool upright = true;         // b3 inside the upright cone
    bool exit_seen = false;      // the current excursion began inside this run
    bool reached_inverted = false;
    Eigen::Vector2d exit_h = Eigen::Vector2d::Zero();  // horizontal part of b3 on leaving the cone
    Eigen::Vector2d last_h = Eigen::Vector2d::Zero();  // ... at the last step outside it
    double start_z = 0.0;
    double min_b3_z = 1.0;
  };
  void update_separation(std::uint64_t k, const std::vector<core::VehicleState>& truth);

  std::vector<plan::VehiclePlan> plans_;
  std::vector<Eigen::Vector3d> planned_target_;  ///< per vehicle (empty: no moving target)
  Eigen::Vector3d target_true_ = Eigen::Vector3d::Zero();
  std::vector<core::VehicleState> present_;      ///< scratch: the states judged for separation
  RecorderOptions options_;
  std::FILE* csv_ = nullptr;
  std::string buffer_;
  std::FILE* positions_ = nullptr;
  std::vector<double> positions_buffer_;
  std::vector<Eigen::Vector3d> p_;  // this step's true positions
  RunMetrics metrics_;
  std::vector<Acc> acc_;
  std::vector<std::pair<double, std::size_t>> sweep_;
};

/// Attitude a vehicle tracking `ref` ideally has: thrust axis along
/// a_ref + g e_z, heading yaw_ref (used for the attitude-error figures only).
Eigen::Vector3d ideal_thrust_axis(const plan::RefSample& ref);

/// True when every vehicle meets the criteria and nobody diverged or was lost.
bool meets(const RunMetrics& m, const SuccessCriteria& c, std::string* why = nullptr);
/// The separation part of meets(): a swarm of n > 1 keeps min_separation_m >= safety_distance_m.
bool meets_separation(std::size_t n, double min_separation_m, double safety_distance_m, std::string* why = nullptr);

/// min(below, the smallest distance between two of `p`): exact (every pair
/// closer than `below` is measured), so the same for any order of `p`.
/// `scratch` is reused across calls.
double min_pairwise_distance(const std::vector<Eigen::Vector3d>& p, double below,
                             std::vector<std::pair<double, std::size_t>>& scratch);

}  // namespace kairos::record
