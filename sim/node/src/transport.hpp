// The sim's side of the wire: every endpoint (through dds/topics.hpp), the
// listeners that fill the command slots and the agents' status, and the start
// handshake. Knows nothing of physics, recording or which vehicle is lost:
// the sim node passes in which vehicles to send states to.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kairos/core/state.hpp"
#include "kairos/dds/dds.hpp"
#include "command_slot.hpp"
#include "shard.hpp"

namespace kairos::sim_node {

class Transport {
 public:
  static constexpr std::uint64_t kNoStep = ~0ull;

  /// The endpoints of shard `shard` of a swarm of `vehicles` (shard.hpp;
  /// {0, 1}: every vehicle). Vehicles are indexed locally 0..ids().size()-1
  /// everywhere below (slot(i), to[i], ...); ids()[i] is vehicle i's id.
  /// Commands outside `envelope` are rejected (command_slot.hpp).
  /// playout_steps > 0: every slot keeps a playout ring (command_slot.hpp).
  /// trace: every liveliness event on stderr.
  Transport(dds::Vendor vendor, int domain, std::size_t vehicles, double dt_s, CommandEnvelope envelope,
            std::uint64_t playout_steps = 0, const dds::Security& security = {}, const ShardSpec& shard = {},
            bool trace = false);
  ~Transport();
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  const std::vector<std::uint32_t>& ids() const { return ids_; }

  /// The start handshake: publishes the initial true states of the whole
  /// swarm (`initial_all`, by id: the planner plans from them; every shard
  /// sends the same ones) until every vehicle of this shard has a plan, its
  /// agent reports flying and its state and command topics are matched. -1
  /// when ready (the plans in `plans`, local index), else the exit code,
  /// after a one-line reason on stderr.
  int start(const std::vector<core::VehicleState>& initial_all, double timeout_s, const std::atomic<bool>& stop,
            std::vector<dds::msg::Plan>& plans);

  /// State k (measured) to every vehicle i with to[i] set; stamped with the
  /// write time (the round trip is measured against it).
  /// plan_id: the revision the agents compute step k with (lockstep re-planning; 0: any).
  void publish_states(std::uint64_t k, const std::vector<core::VehicleState>& measured, const std::vector<char>& to,
                      std::uint32_t plan_id = 0);
  /// Makes the kairos/target writer (before start(): the planner's reader
  /// matches it during the handshake, and every fix reaches it).
  void enable_target();
  /// The kairos/target writer has matched a reader (the planner's).
  bool target_matched() const { return target_w_.matched_count() >= 1; }
  /// The target's fix of step k on kairos/target (enable_target() first).
  void publish_target(std::uint64_t k, double t_s, const Eigen::Vector3d& fix_w);
  /// Plan samples that arrived since the last call (the sim's thread only, after start()).
  std::vector<dds::msg::Plan> take_plans();
  /// Waits at most timeout_ns for a Plan sample.
  void wait_plans(std::int64_t timeout_ns) { plan_r_.wait_for_data(std::chrono::nanoseconds(std::max<std::int64_t>(timeout_ns, 100'000))); }
  /// The sim wrote the planner's input for plan revision `plan_id` at input_ns:
  /// an agent's AgentStatus reporting that revision adopted at plan_switch_ns
  /// counts plan_switch_ns - input_ns towards its re-plan latency.
  void revision_input(std::uint32_t plan_id, std::int64_t input_ns);
  /// Vehicle i's worst re-plan latency so far [ns], 0: none (locked).
  std::int64_t replan_latency_max_ns(std::size_t i) const { return agents_[i].latency_max_ns; }
  /// Waits (at most `timeout` in all) until every state written is acknowledged
  /// by every matched reader, so that a reader behind (a recorder) gets its
  /// repairs before the sim exits. False when the time ran out.
  bool drain_states(std::chrono::milliseconds timeout);
  /// Some vehicle's state topic has a reader besides its agent (a recorder, a monitor).
  bool states_shared() const;
  /// How many states publish_states wrote to vehicle i (the sim's thread only).
  std::uint64_t states_published(std::size_t i) const { return states_published_[i]; }
  /// True states of step k of this shard's vehicles, live flags per vehicle,
  /// in chunks (shard_swarm).
  void publish_swarm(std::uint64_t k, const std::vector<core::VehicleState>& truth, const std::vector<char>& live);

  // --- guarded by mutex(): the listeners fill these ---
  std::mutex& mutex() { return mu_; }
  const CommandSlot& slot(std::size_t i) const { return slots_[i]; }
  /// The agent reported it is done.
  bool done(std::size_t i) const;
  int alive_writers() const { return alive_writers_; }
  /// When a liveliness loss was last reported (kNever: none).
  std::int64_t last_loss_ns() const { return last_loss_ns_; }
  /// Lockstep: wake wait() once every vehicle i with awaiting[i] set has
  /// answered step k (one wake-up, not one per command); kNoStep: never.
  void await(std::uint64_t k, const std::vector<char>& awaiting);
  /// Blocks (the lock released) until woken (await, a liveliness change) or
  /// for at most `timeout_ns`.
  void wait(std::unique_lock<std::mutex>& l, std::int64_t timeout_ns);

  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();

 private:
  struct AgentSeen {
    bool seen = false;
    std::uint8_t phase = 0;
    std::string note;
    /// The agent of this vehicle: the participant whose Status writer first
    /// reported the id flying (the ready handshake; start() waits for it).
    /// From then on only that participant's command writer answers the
    /// vehicle's steps (slots_[i].agent) and only its status counts.
    dds::SampleInfo writer{};
    std::int64_t latency_max_ns = 0;  // re-plan latency (revision_input)
  };
  void note_switch_locked(AgentSeen& a, std::uint32_t plan_id, std::int64_t switch_ns);

  ShardSpec shard_;
  std::size_t n_total_;
  std::vector<std::uint32_t> ids_;
  std::vector<std::size_t> local_;  // vehicle id -> local index (kNotOurs: another shard's)
  static constexpr std::size_t kNotOurs = ~std::size_t{0};
  std::size_t n_;
  int domain_;
  double dt_s_;
  CommandEnvelope envelope_;
  std::unique_ptr<dds::Participant> p_;
  std::vector<dds::Writer<dds::msg::VehicleState>> state_w_;
  std::vector<std::uint64_t> states_published_;
  std::vector<dds::Reader<dds::msg::Command>> cmd_r_;
  dds::Reader<dds::msg::Plan> plan_r_;
  dds::Writer<dds::msg::SwarmState> swarm_w_;
  dds::Writer<dds::msg::TargetFix> target_w_;
  dds::Reader<dds::msg::AgentStatus> status_r_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<CommandSlot> slots_;
  std::vector<AgentSeen> agents_;
  int alive_writers_ = 0;
  std::int64_t last_loss_ns_ = kNever;
  std::uint64_t awaited_step_ = kNoStep;
  std::vector<char> awaiting_;  // vehicles whose answer to awaited_step_ is still to come
  std::size_t awaiting_left_ = 0;
  std::vector<std::int64_t> revision_input_ns_;  // by plan_id, kNever: unknown
  std::vector<std::pair<std::uint32_t, std::int64_t>> switches_;  // (plan_id, ns) by local index: the newest reported
};

}  // namespace kairos::sim_node
