// The in-process run's share of a running catch: the scripted faults and
// joins, the target's fixes into the planner, and each plan revision handed to the
// pilots and the recorder at the step it is made. kairos-planner does the
// same over DDS with the same CatchReplanner, so both re-plan at the same steps.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "kairos/agent/pilot.hpp"
#include "kairos/plan/catch_replanner.hpp"
#include "kairos/record/recorder.hpp"
#include "kairos/scenario/scenario.hpp"
#include "kairos/world/world.hpp"

namespace kairos::launch {

class InprocessReplan {
 public:
  /// Does nothing when the scenario does not re-plan (no moving target, no
  /// faults, no joins). `out_dir` non-empty: writes target.csv and revisions.csv there.
  InprocessReplan(const scenario::Scenario& s, std::size_t n, const plan::PlanResult& initial, record::Recorder& recorder,
                  const std::string& out_dir);
  ~InprocessReplan();
  InprocessReplan(const InprocessReplan&) = delete;
  InprocessReplan& operator=(const InprocessReplan&) = delete;

  /// Step k, after world.measure() and before the pilots' update: faults and
  /// joins due at k, the target's fix of k, a revision if one is due (every pilot of
  /// the team switches at k: the planner's input and the switch are one step).
  void step(std::uint64_t k, world::World& world, std::vector<agent::Pilot>& pilots);
  /// Vehicle i was taken out by a scripted fault: its agent is gone, it sends
  /// no command from that step on (as over DDS).
  bool removed(std::size_t i) const { return i < removed_.size() && removed_[i]; }

 private:
  std::optional<plan::CatchReplanner> planner_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> faults_;  ///< (step, vehicle)
  std::vector<std::pair<std::uint64_t, std::uint32_t>> joins_;   ///< (step, vehicle)
  double t_b_s_ = 0.0;
  double accel_max_mps2_ = 0.0;
  record::Recorder& recorder_;
  std::FILE* target_csv_ = nullptr;
  std::FILE* revisions_csv_ = nullptr;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<char> removed_;
};

}  // namespace kairos::launch
