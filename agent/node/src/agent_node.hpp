// The agent node: one vehicle's pilot behind DDS. Owns its readers/writers,
// converts messages (kairos_wire) and holds the time logic; the controller
// itself is the pure agent::Pilot, called exactly as the in-process run does
// (t = step * dt computed from the step index, never taken from the wire).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "kairos/agent/pilot.hpp"
#include "kairos/control/vehicle_controller.hpp"
#include "kairos/dds/dds.hpp"
#include "delay_predictor.hpp"

namespace kairos::agent_node {

/// Test hook (fault injection for the system tests; never used in a real run).
struct Fault {
  enum Kind { kNone, kNanAtStep, kHangAtStep, kExitAtStep, kKillAtStep } kind = kNone;
  std::uint64_t step = 0;
};
/// Parses none | nan-at-step:K | hang-at-step:K | exit-at-step:K | kill-at-step:K.
std::optional<Fault> parse_fault(const std::string& text);

struct AgentOptions {
  std::uint32_t id = 0;
  control::ControllerConfig controller;  ///< the scenario's controller section (and --controller)
  agent::ReplanLimits replan_limits;      ///< the scenario's envelope for re-plan transitions (as in process)
  double dt_s = 1e-3;
  std::uint64_t last_step = 10000;  ///< the run ends after answering this step
  dds::Vendor vendor = dds::Vendor::Cyclone;
  int domain = 0;
  dds::Security security;
  double plan_timeout_s = 60.0;
  double idle_timeout_s = 10.0;
  /// The sim applies the command answering state k at step k + playout_steps
  /// (kairos-sim --playout-steps, the same number): the pilot is given the
  /// state predicted at that step (delay_predictor.hpp). 0: no prediction.
  std::uint64_t playout_steps = 0;
  Fault fault;
};

// Two threads, one lock (mu_): once the plan is in, each state is answered
// on the state reader's callback (the middleware's receive thread: the
// controller and one write, short as dds.hpp asks), while the main thread
// keeps the liveliness, the status and the timeouts. The state of the flight
// (pilot, last step, flags) is guarded by mu_. Lock order: the vendor's
// state-reader lock (held while it runs the callback) > mu_ > the plan
// reader and the command writer; so the main thread, under mu_, only takes
// plans and writes a command (answer_waiting), never touches the state reader.
// Plan revisions are taken with each state, before the step's command: a
// state stamped with a plan_id above the one held is parked until that
// revision arrives (lockstep re-planning, so every agent switches at the same
// step; the main thread answers it, bounded by the idle timeout); a
// Plan sample for this vehicle with a plan_id above the one flown is held and
// adopted (agent::Pilot::replan) at the first step whose t is at or after its
// first phase's t_start_s (the planner's "from now"; a plan that arrives later
// is adopted at once), and a Status sample reports the switch.
class AgentNode {
 public:
  AgentNode(AgentOptions o, const std::atomic<bool>& stop);
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;

  /// Runs to the end; returns the process exit code.
  int run();

 private:
  dds::msg::AgentStatus status_msg(std::uint8_t phase, const std::string& note) const;
  void write_status(const dds::msg::AgentStatus& st);
  void publish_status(std::uint8_t phase, const std::string& note);  // status_msg + write_status
  void keep_alive();  // asserts the Status writer's liveliness every dds::kStatusAssertPeriod
  void drain_states();                           // takes every state sample, handles the newest (under mu_)
  void close_flight();                           // no more answers from the callback (closed_, callback removed)
  void drain_plans();                            // takes every plan sample, keeps the newest revision for us
  void adopt_due_plan(double t, const core::VehicleState& measured);  // replan() once the revision is due
  std::uint32_t held_plan_id() const;     // the newest revision held (pending, else flown)
  int answer_waiting(std::unique_lock<std::mutex>& l);  // the parked state, once its revision is in (-1: flying)
  void handle(const dds::msg::VehicleState& s);  // one state -> one command
  int wait_plan();                               // -1 on success, else exit code
  int wait_matched();                            // -1 once the sim's endpoints match, else exit code

  AgentOptions o_;
  const std::atomic<bool>& stop_;
  std::mutex mu_;                    // declared before the readers: outlives their callbacks
  std::condition_variable done_cv_;  // the callback -> run(): the last step is answered
  bool closed_ = false;              // run() left the loop: the callback answers nothing more
  std::uint64_t steps_ = 0;
  std::unique_ptr<dds::Participant> p_;
  dds::Writer<dds::msg::AgentStatus> status_w_;
  std::atomic<std::int64_t> last_assert_ns_{0};  // either thread writes the status
  dds::Reader<dds::msg::Plan> plan_r_;
  dds::Reader<dds::msg::VehicleState> state_r_;
  dds::Writer<dds::msg::Command> cmd_w_;
  std::unique_ptr<agent::Pilot> pilot_;
  std::unique_ptr<DelayPredictor> predictor_;  // playout_steps > 0
  std::optional<plan::VehiclePlan> pending_;   // a newer revision, not yet due
  double switch_t_s_ = -1.0;                   // sim time the revision flown was adopted (-1: the first plan)
  std::int64_t switch_ns_ = 0;                 // CLOCK_MONOTONIC then (0: the first plan)

  bool has_last_ = false;
  std::uint64_t last_step_ = 0;  // the newest step answered
  dds::msg::Command last_cmd_{};
  bool hung_ = false;
  bool done_ = false;  // the last step is answered
  bool first_state_ = false;
  std::optional<dds::msg::VehicleState> waiting_;  // a state parked for its revision (lockstep re-planning)
  std::int64_t waiting_since_ns_ = 0;
  bool liveliness_refused_ = false;  // keep_alive() reported a refused assertion (main thread only)
  std::int64_t last_state_ns_ = 0;
};

}  // namespace kairos::agent_node
