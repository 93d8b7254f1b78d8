// Whether a command sample answers a step: one rule, used by the transport's
// listeners (and by the tests), free of middleware calls.
#pragma once

#include <cstdint>

#include "kairos/dds/messages.hpp"

namespace kairos::sim_node {

/// The newest command of one vehicle that answers a step (kept by the listener).
struct CommandSlot {
  bool has = false;
  dds::msg::Command cmd{};
  std::int64_t recv_ns = 0;  ///< monotonic receive time
};

/// What one command sample read on vehicle `id`'s topic is to the sim.
enum class Offer {
  kAnswer,   ///< answers its step: it becomes the slot's command
  kOlder,    ///< older than the slot's command (overtaken); a repeat of its step replaces it
  kForeign,  ///< names another vehicle
};
/// The one place that decides whether a sample answers a step; on kAnswer
/// the slot holds it afterwards.
inline Offer offer(CommandSlot& slot, std::uint32_t id, const dds::msg::Command& c, std::int64_t recv_ns) {
  if (c.id != id) return Offer::kForeign;
  if (slot.has && c.step < slot.cmd.step) return Offer::kOlder;  // keep the newest
  slot.has = true;
  slot.cmd = c;
  slot.recv_ns = recv_ns;
  return Offer::kAnswer;
}

}  // namespace kairos::sim_node
