// The sim node: the World and the Recorder of the in-process run behind DDS.
// transport.hpp owns the endpoints; loss_detector.hpp decides which vehicles
// are lost; this file holds the two clocks around one step function.
//
// Lockstep reproduces the in-process loop exactly: for k = 0..steps,
// measured = world.measure(); the agents answer state k; record(k, truth,
// measured, commands); world.step(commands) if k < steps. Real time runs the
// same step on the wall clock, holding each vehicle's newest command.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "kairos/dds/dds.hpp"
#include "kairos/plan/revision_schedule.hpp"
#include "kairos/loss/loss_detector.hpp"
#include "kairos/record/metrics_json.hpp"
#include "kairos/record/recorder.hpp"
#include "kairos/scenario/sim.hpp"
#include "kairos/world/world.hpp"
#include "shard.hpp"
#include "transport.hpp"
#include "transport_stats.hpp"

namespace kairos::sim_node {

enum class Mode { kLockstep, kRealtime };

struct SimOptions {
  scenario::SimScenario scenario;
  std::size_t agents = 0;
  std::uint64_t seed = 0;
  Mode mode = Mode::kLockstep;
  double rate = 1.0;  ///< realtime: sim seconds per wall second
  dds::Vendor vendor = dds::Vendor::Cyclone;
  int domain = 0;
  dds::Security security;
  std::string out_dir;
  double start_timeout_s = 60.0;
  int step_timeout_ms = 2000;
  double log_hz = 0.0;  ///< 0: the scenario's (thinned for large N, as in process)
  /// Playout delay D: step k integrates the command answering state k - D
  /// (the agents predict over it: kairos-agent --playout-steps, the same
  /// number). 0: lockstep integrates state k's answer, real time the newest.
  std::uint64_t playout_steps = 0;
  std::string latency_out;  ///< lockstep: CSV step,vehicle,rtt_ns of every answered vehicle-step (kairos-bench)
  /// --shard S/M: integrate only vehicles i = S (mod M) of the `agents`
  /// (shard.hpp); metrics.json then holds those vehicles and a "shard"
  /// object, and positions.bin the true positions for the launcher's merge.
  ShardSpec shard;
  /// Trace the gate's waits and every liveliness event on stderr
  /// (KAIROS_SIM_DEBUG=1, read once by main).
  bool trace = false;
};

class SimNode {
 public:
  SimNode(SimOptions o, const std::atomic<bool>& stop);
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  /// Runs start, flight and the write-up; returns the process exit code.
  int run();

 private:
  struct VehicleLoss {  // the sim's per-vehicle transport counts
    std::uint64_t late = 0, missing = 0;
    bool lost = false;
    std::string reason;
    double lost_at_s = -1.0;
  };

  record::ExitReason run_lockstep();
  record::ExitReason run_realtime();
  // The two clocks differ only in how they wait for step k's commands; then:
  /// Commands for step k from the slots (locked): lockstep takes step k's
  /// answers only, real time holds each vehicle's newest command.
  void collect_locked(std::uint64_t k);
  void collect_playout_locked(std::uint64_t k, std::size_t i, const CommandSlot& sl, bool hold);
  /// Records step k and integrates to k + 1, sending state k + 1 first.
  void advance(std::uint64_t k);
  /// Feeds the transport's answers and liveliness to the detector; names and
  /// applies the losses at now_ns (locked).
  void detect_locked(std::uint64_t k, std::int64_t now_ns);
  void publish_states(std::uint64_t k, const std::vector<char>& to);
  // Re-planning (scenario replans(): a moving target or scripted faults).
  /// Step k, measured, before its states go out: the scripted faults of k,
  /// the target's fix of k and, in lockstep, the gate: when a revision is due
  /// at k (schedule_), the swarm sample of k goes to the planner and the states
  /// of k wait (bounded) until the sim holds that revision for every vehicle
  /// present; they are stamped with it. Records step k - 1 first when it
  /// changes what the recorder holds. False: the revision never came.
  bool before_states(std::uint64_t k, const std::function<void()>& record_previous);
  /// Plan revisions received: to the recorder (their step's figures).
  void take_revisions();
  /// Vehicle i in the planner's team: not out by a fault, not lost.
  bool in_team(std::size_t i) const { return !removed_[i] && !loss_[i].lost; }
  /// Vehicle i leaves the team (a fault or a loss): a revision is due, as in
  /// CatchReplanner::remove; a second leave changes nothing.
  void leave_team(std::size_t i) {
    if (schedule_ && in_team(i)) schedule_->team_changed();
  }

  SimOptions o_;
  const std::atomic<bool>& stop_;
  std::vector<std::uint32_t> ids_;  // vehicle id of each local index (all of them unless sharded)
  std::size_t n_ = 0;               // vehicles of this sim
  std::uint64_t steps_ = 0;
  std::uint64_t k_tb_ = 0;
  std::int64_t step_timeout_ns_ = 0;

  std::vector<core::VehicleState> initial_;  // the whole swarm's (the plan and the start handshake need every one)
  std::unique_ptr<world::World> world_;
  std::unique_ptr<record::Recorder> recorder_;
  Transport transport_;
  loss::LossDetector detector_;  // main thread only
  TransportStats stats_;

  std::int64_t request_ns_ = 0;           // when the newest state was sent
  std::vector<core::Command> commands_;   // step k's
  std::vector<core::VehicleState> truth_;
  std::vector<core::VehicleState> measured_k_;  // step k's measurement, until recorded
  std::vector<std::uint64_t> last_used_;  // step of each vehicle's command last integrated
  CommandEnvelope envelope_;
  std::vector<char> rejected_logged_;  // the first rejected / foreign command of each vehicle is named on stderr
  std::vector<char> foreign_logged_;
  std::vector<VehicleLoss> loss_;

  // Re-planning.
  bool replans_ = false;
  std::vector<std::pair<std::uint64_t, std::size_t>> faults_;  // (step, local index)
  std::vector<char> removed_;                   // out by a scripted fault (not lost, owes no command)
  std::optional<plan::RevisionSchedule> schedule_;  // lockstep: the planner's calendar (which step, which plan_id)
  std::vector<std::uint32_t> flown_plan_;       // newest plan_id handed to the recorder
  std::uint32_t stamp_plan_ = 0;                // the plan_id states are stamped with
  bool gate_failed_ = false;
  Eigen::Vector3d target_k_ = Eigen::Vector3d::Zero();  // the target's true position at the step being recorded
};

}  // namespace kairos::sim_node
