// The target fixes kairos-planner has received and not yet folded into its
// estimate, in step order. A fix from the wire is taken only when it can be
// the sim's: a finite position (wire::fix_position), a step of the sim's fix
// schedule (a multiple of fix_every within the run: world::Target::fix) and
// a step not taken before. Anything else (a corrupted sample, another
// writer's) is refused with its reason and cannot hold up the queue: a fix
// dated far ahead would otherwise block every fix behind it, and a NaN one
// would make every later plan NaN. No DDS, clocks or I/O: samples are
// passed in.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "kairos/dds/messages.hpp"

namespace kairos::planner_node {

class FixQueue {
 public:
  struct Fix {
    std::uint64_t step = 0;
    Eigen::Vector3d p_w = Eigen::Vector3d::Zero();  ///< measured position, world [m]
  };

  /// fix_every >= 1 [steps] (Core::fix_every_steps), last_step: the run's (scenario::last_step).
  FixQueue(std::uint64_t fix_every, std::uint64_t last_step);

  /// Takes the sample; returns "" when taken, else why it is refused.
  std::string offer(const dds::msg::TargetFix& m);
  /// The oldest queued fix of a step <= k (none: nullopt); it is then taken.
  std::optional<Fix> pop_through(std::uint64_t k);

  /// The newest step popped (-1: none yet).
  std::int64_t popped_through() const { return popped_; }
  std::uint64_t refused() const { return refused_; }

 private:
  std::uint64_t fix_every_, last_step_;
  std::map<std::uint64_t, Eigen::Vector3d> queued_;  // by step
  std::int64_t popped_ = -1;
  std::uint64_t refused_ = 0;
};

}  // namespace kairos::planner_node
