// The agent node: one vehicle's pilot behind DDS. Owns its readers/writers,
// converts messages (kairos_wire) and holds the time logic; the controller
// itself is the pure agent::Pilot, called exactly as the in-process run does
// (t = step * dt computed from the step index, never taken from the wire).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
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

// Single-threaded: the main thread waits on the state reader, runs the
// controller and writes the command; no middleware callback runs kairos code
// (dds.hpp: callbacks must be short), so nothing here is shared between threads.
// Plan revisions are taken on this thread too, before each step's command: a
// state stamped with a plan_id above the one held waits (bounded) for that
// revision (lockstep re-planning, so every agent switches at the same step); a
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
  void publish_status(std::uint8_t phase, const std::string& note);
  void keep_alive();  // asserts the Status writer's liveliness every dds::kStatusAssertPeriod
  void drain_states();                           // takes every state sample, handles the newest
  void drain_plans();                            // takes every plan sample, keeps the newest revision for us
  void adopt_due_plan(double t, const core::VehicleState& measured);  // replan() once the revision is due
  bool await_plan(std::uint32_t plan_id);  // lockstep: holds revision plan_id (waits, bounded); false: stop
  void handle(const dds::msg::VehicleState& s);  // one state -> one command
  int wait_plan();                               // -1 on success, else exit code
  int wait_matched();                            // -1 once the sim's endpoints match, else exit code

  AgentOptions o_;
  const std::atomic<bool>& stop_;
  std::uint64_t steps_ = 0;
  std::unique_ptr<dds::Participant> p_;
  dds::Writer<dds::msg::AgentStatus> status_w_;
  std::int64_t last_assert_ns_ = 0;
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
  bool plan_wait_failed_ = false;
  std::int64_t last_state_ns_ = 0;
};

}  // namespace kairos::agent_node
