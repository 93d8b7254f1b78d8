#include "fix_queue.hpp"

#include <algorithm>

#include "kairos/wire/wire.hpp"

namespace kairos::planner_node {

FixQueue::FixQueue(std::uint64_t fix_every, std::uint64_t last_step)
    : fix_every_(std::max<std::uint64_t>(1, fix_every)), last_step_(last_step) {}

std::string FixQueue::offer(const dds::msg::TargetFix& m) {
  std::string why;
  if (m.target != 0)
    why = "target " + std::to_string(m.target) + " (the catch has target 0 only)";
  else if (m.step > last_step_ || m.step % fix_every_ != 0)
    why = "step " + std::to_string(m.step) + " is not a fix step of this run (every " + std::to_string(fix_every_) +
          " up to " + std::to_string(last_step_) + ")";
  else if (static_cast<std::int64_t>(m.step) <= popped_ || queued_.count(m.step))
    why = "a second fix of step " + std::to_string(m.step);
  if (why.empty()) {
    try {
      queued_.emplace(m.step, wire::fix_position(m));
      return "";
    } catch (const wire::WireError& e) {
      why = e.what();
    }
  }
  ++refused_;
  return why;
}

std::optional<FixQueue::Fix> FixQueue::pop_through(std::uint64_t k) {
  if (queued_.empty() || queued_.begin()->first > k) return std::nullopt;
  const Fix f{queued_.begin()->first, queued_.begin()->second};
  queued_.erase(queued_.begin());
  popped_ = static_cast<std::int64_t>(f.step);
  return f;
}

}  // namespace kairos::planner_node
