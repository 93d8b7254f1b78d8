// The sim node: the World and the Recorder of the in-process run behind DDS.
// Owns every reader/writer, converts messages (kairos_wire) and holds the
// time logic (lockstep / realtime); the physics is the pure world::World.
//
// Lockstep reproduces the in-process loop exactly: for k = 0..steps,
// measured = world.measure(); the agents answer state k; record(k, truth,
// measured, commands); world.step(commands) if k < steps.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "kairos/dds/dds.hpp"
#include "kairos/record/recorder.hpp"
#include "kairos/scenario/sim.hpp"
#include "kairos/world/world.hpp"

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
  std::string out_dir;
  double start_timeout_s = 60.0;
  int step_timeout_ms = 2000;
  double log_hz = 0.0;  ///< 0: the scenario's (thinned for large N, as in process)
  std::string latency_out;  ///< lockstep: CSV step,vehicle,rtt_ns of every answered vehicle-step (kairos-bench)
};

class SimNode {
 public:
  SimNode(SimOptions o, const std::atomic<bool>& stop);
  ~SimNode();
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  /// Runs start, flight and the write-up; returns the process exit code.
  int run();

 private:
  struct Slot {  // newest command of one vehicle (filled by the listener)
    bool has = false;
    dds::msg::Command cmd{};
    std::int64_t recv_ns = 0;
  };
  struct AgentSeen {
    bool seen = false;
    std::uint8_t phase = 0;
    std::string note;
  };

  int start();  // -1 when every agent is ready, else the exit code
  void publish_swarm(std::uint64_t k, const std::vector<core::VehicleState>& truth);
  void publish_states(std::uint64_t k, const std::vector<core::VehicleState>& measured, const std::vector<char>& which);
  void lose(std::size_t i, std::uint64_t k, const std::string& reason);
  // Liveliness losses not yet attributed: blame the vehicles that do not
  // answer (lockstep: pending for step k; realtime: stalest commands). Locked.
  void attribute_deaths_locked(std::uint64_t k, std::int64_t now, std::int64_t silent_since, std::vector<std::size_t>& out);
  void run_lockstep(std::vector<core::Command>& commands, std::string& exit_reason);
  void run_realtime(std::vector<core::Command>& commands, std::string& exit_reason);
  void check_nonfinite(std::uint64_t k, const std::vector<core::Command>& commands);

  SimOptions o_;
  const std::atomic<bool>& stop_;
  std::size_t n_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t k_tb_ = 0;

  std::unique_ptr<dds::Participant> p_;
  std::vector<dds::Writer<dds::msg::VehicleState>> state_w_;
  std::vector<dds::Reader<dds::msg::Command>> cmd_r_;
  dds::Reader<dds::msg::Plan> plan_r_;
  dds::Writer<dds::msg::SwarmState> swarm_w_;
  dds::Reader<dds::msg::AgentStatus> status_r_;

  std::vector<core::VehicleState> initial_;
  std::unique_ptr<world::World> world_;
  std::unique_ptr<record::Recorder> recorder_;
  std::vector<dds::msg::Plan> plans_;
  std::vector<char> have_plan_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Slot> slots_;
  // Lockstep: the step whose commands the loop waits for and how many live
  // vehicles have not answered it yet. The command listeners wake the loop
  // once, when the last answer arrives, not once per command (bench/FINDINGS.md
  // F4); in real time (awaited_step_ = kNoStep) they never wake it: the loop
  // runs on the clock.
  static constexpr std::uint64_t kNoStep = ~0ull;
  std::uint64_t awaited_step_ = kNoStep;
  std::size_t awaited_left_ = 0;
  std::vector<AgentSeen> agents_;
  int alive_writers_ = 0;            // Status writers alive (liveliness)
  std::int64_t death_event_ns_ = 0;  // when a liveliness loss was last reported
  std::vector<char> dead_;           // a liveliness loss was attributed to this vehicle

  std::vector<char> live_;
  std::vector<char> nonfinite_logged_;
  std::vector<record::VehicleMetrics> loss_;  // lost / missing / late per vehicle
  // Transport figures.
  std::vector<std::vector<std::uint64_t>> age_hist_;  // realtime: per vehicle, ages 0..kAgeBins-1 (last: overflow)
  std::vector<std::uint64_t> rtt_hist_us_;            // state write -> command received [us]
  struct LatencyRow { std::uint64_t step; std::uint32_t vehicle; std::int64_t rtt_ns; };
  std::vector<LatencyRow> latency_;                   // --latency-out (lockstep), written at the end
  std::uint64_t overruns_ = 0;                        // realtime ticks started late (> 1 period)
  std::int64_t slip_ns_ = 0;                          // realtime: wall-clock origin moved (CPU starvation)
  double time_to_start_s_ = 0.0;
  double wall_s_ = 0.0;
};

}  // namespace kairos::sim_node
