// A fixed command delay of D steps: the commands computed at step k are the
// ones integrated over step k + D. Before the first command arrives (steps
// 0 .. D-1) the plant gets core::Command{} (motors idle), as kairos-sim does
// for a step with no command yet. D = 0 hands the computed commands through
// untouched. Pure.
#pragma once

#include <cstdint>
#include <vector>

#include "kairos/core/state.hpp"

namespace kairos::sweep {

class CommandDelay {
 public:
  CommandDelay(std::size_t vehicles, std::uint64_t delay_steps)
      : delay_(delay_steps), ring_(delay_steps, std::vector<core::Command>(vehicles)) {}

  std::uint64_t delay_steps() const { return delay_; }

  /// Takes the commands computed at this step (call once per integrated
  /// step) and returns the ones to integrate now; valid until the next call.
  const std::vector<core::Command>& apply(const std::vector<core::Command>& computed) {
    if (delay_ == 0) return computed;
    std::vector<core::Command>& slot = ring_[head_];
    out_.swap(slot);  // the oldest: computed D steps ago
    slot = computed;
    head_ = (head_ + 1) % ring_.size();
    return out_;
  }

 private:
  std::uint64_t delay_;
  std::vector<std::vector<core::Command>> ring_;
  std::vector<core::Command> out_;
  std::size_t head_ = 0;
};

}  // namespace kairos::sweep
