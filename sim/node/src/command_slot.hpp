// Whether a command sample answers a step: one rule, used by the transport's
// listeners (and by the tests), free of middleware calls. It checks, in this
// order, who wrote the sample (only the vehicle's own agent), which vehicle
// it names, whether its numbers are a command this airframe can be given
// (finite, inside the envelope), and whether it is newer than the slot's.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "kairos/core/state.hpp"
#include "kairos/dds/dds.hpp"
#include "kairos/dds/messages.hpp"
#include "kairos/dynamics/airframe.hpp"

namespace kairos::sim_node {

/// The commands the sim integrates: |thrust| <= thrust_bound_n and every
/// body torque component |tau_j| <= torque_bound_nm, all finite.
struct CommandEnvelope {
  double thrust_bound_n = 0.0;
  double torque_bound_nm = 0.0;
};

/// The envelope rejects broken or foreign senders, not aggressive control:
/// the agents' controllers know no actuator limits, and a sliding-mode
/// attitude loop asks far beyond what rotors could give in its transients
/// (on the default airframe up to 11 N m of torque in helix.yaml's first
/// 20 ms, 9 N of thrust), which the in-process run integrates and the
/// distributed one must too (lockstep is byte-identical). So the bound is
/// physical but generous:
///  - thrust: kHeadroom x kThrustToWeight x m g. A quadrotor's thrust-to-
///    weight ratio is at most about 4 (the default thrust_max_n, 20 N, is
///    4 m g for 0.5 kg); 4x headroom on that: 78 N for the default airframe;
///  - torque: that thrust at a kLeverArmM arm (no rotor of a sub-kilogram
///    frame sits this far from the CoM): 39 N m for the default airframe;
///  - declared actuator limits (airframe.limits) widen it to kHeadroom x
///    their maxima when that is larger, never narrow it: the actuator model
///    clamps a saturating command exactly as in process.
inline constexpr double kHeadroom = 4.0;
inline constexpr double kThrustToWeight = 4.0;
inline constexpr double kLeverArmM = 0.5;

inline CommandEnvelope envelope_for(const dynamics::AirframeParams& a) {
  CommandEnvelope e;
  e.thrust_bound_n = kHeadroom * kThrustToWeight * a.mass_kg * core::kGravity;
  e.torque_bound_nm = e.thrust_bound_n * kLeverArmM;
  if (a.limits_enabled) {
    e.thrust_bound_n = std::max(e.thrust_bound_n, kHeadroom * std::max(a.thrust_max_n, std::abs(a.thrust_min_n)));
    e.torque_bound_nm = std::max(e.torque_bound_nm, kHeadroom * a.torque_max_nm);
  }
  return e;
}

/// False for a non-finite command or one outside the envelope (NaN fails every comparison).
inline bool within(const CommandEnvelope& e, const dds::msg::Command& c) {
  if (!(std::abs(c.thrust_n) <= e.thrust_bound_n)) return false;
  for (double t : c.torque_b)
    if (!(std::abs(t) <= e.torque_bound_nm)) return false;
  return true;
}

/// One vehicle's command topic as the sim sees it: the newest command that
/// answers a step, the agent it accepts commands from, and what it refused.
/// Filled by the listener, read under the transport's lock.
struct CommandSlot {
  bool has = false;
  dds::msg::Command cmd{};
  std::int64_t recv_ns = 0;  ///< monotonic receive time
  /// The participant of the agent that completed the ready handshake for
  /// this id (its Status writer; see Transport). Not known: no writer is the
  /// agent yet, so every sample is foreign.
  dds::SampleInfo agent{};
  std::uint64_t rejected = 0;  ///< the agent's commands refused as non-finite / out of envelope
  std::uint64_t foreign = 0;   ///< samples from any other writer, ignored
  /// The agent's newest sample was rejected and no valid one came since.
  bool rejected_since_answer = false;
  /// Playout (kairos-sim --playout-steps D > 0): the valid commands by the
  /// step they answer, slot step % size (size D + kPlayoutSlack), so that
  /// step j integrates the answer to state j - D even when newer ones came.
  struct Played {
    bool has = false;
    dds::msg::Command cmd{};
  };
  std::vector<Played> playout;
  /// The newest valid command answering a state <= s still in the playout
  /// ring (nullptr: none).
  const dds::msg::Command* played(std::uint64_t s) const {
    const std::uint64_t n = playout.size();
    for (std::uint64_t back = 0; back < n && back <= s; ++back) {
      const Played& p = playout[(s - back) % n];
      if (p.has && p.cmd.step == s - back) return &p.cmd;
    }
    return nullptr;
  }
};
/// Ring entries beyond the playout delay: commands this many steps late are
/// still found (older ones count as missing).
inline constexpr std::uint64_t kPlayoutSlack = 256;

/// What one command sample read on vehicle `id`'s topic is to the sim.
enum class Offer {
  kAnswer,    ///< answers its step: it becomes the slot's command
  kOlder,     ///< older than the slot's command (overtaken); a repeat of its step replaces it
  kOtherId,   ///< names another vehicle
  kRejected,  ///< non-finite or outside the envelope: counted, never integrated, answers nothing
  kForeign,   ///< written by another participant than the vehicle's agent: counted, ignored
};
/// The one place that decides whether a sample answers a step; on kAnswer
/// the slot holds it afterwards.
inline Offer offer(CommandSlot& slot, std::uint32_t id, const dds::msg::Command& c, const dds::SampleInfo& from,
                   const CommandEnvelope& env, std::int64_t recv_ns) {
  if (!slot.agent.same_participant(from)) {
    ++slot.foreign;
    return Offer::kForeign;
  }
  if (c.id != id) return Offer::kOtherId;
  if (!within(env, c)) {
    ++slot.rejected;
    slot.rejected_since_answer = true;
    return Offer::kRejected;
  }
  if (!slot.playout.empty()) {  // every valid command keeps its place for the playout, overtaken or not
    CommandSlot::Played& p = slot.playout[c.step % slot.playout.size()];
    if (!p.has || p.cmd.step <= c.step) p = {true, c};
  }
  if (slot.has && c.step < slot.cmd.step) return Offer::kOlder;  // keep the newest
  slot.has = true;
  slot.cmd = c;
  slot.recv_ns = recv_ns;
  slot.rejected_since_answer = false;
  return Offer::kAnswer;
}

}  // namespace kairos::sim_node
