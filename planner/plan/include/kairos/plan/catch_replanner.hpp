// The running catch's planner: folds in the target's fixes (TargetEstimator),
// keeps the team (vehicles lost or joining), decides at which steps to re-plan
// and makes each revision with replan_catch at the same absolute t_b. Pure:
// steps, times, fixes and positions are passed in; the in-process runner and
// kairos-planner both drive exactly this, so they re-plan at the same steps
// with the same numbers.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "kairos/plan/mission.hpp"
#include "kairos/plan/revision_schedule.hpp"
#include "kairos/plan/target_estimator.hpp"

namespace kairos::plan {

struct ReplannerConfig {
  CatchMission mission;
  TargetEstimatorParams estimator;
  double dt_s = 1e-3;
  /// Timed re-plans every this many steps (0: none), never within freeze_s
  /// of t_b (a TBG window that short would ask for large accelerations for a
  /// correction the estimate no longer improves much).
  std::uint64_t every_steps = 0;
  double freeze_s = 0.5;
};

/// The revision calendar of a planner built from `config` (a lockstep sim
/// keeps this one alone).
RevisionSchedule schedule_of(const ReplannerConfig& config);

/// One plan revision for the vehicles present.
struct Revision {
  std::uint32_t plan_id = 1;
  double t_s = 0.0;                          ///< when it was made (its phases start here)
  Eigen::Vector3d target_w = Eigen::Vector3d::Zero();  ///< predicted target position at t_b
  std::vector<VehiclePlan> plans;            ///< one per vehicle present, ascending id
  std::vector<std::uint32_t> late_ids;       ///< vehicles that cannot make t_b: later meeting
  /// Joiners left out: the team could not re-space for them by t_b (a slot
  /// out of a member's reach). The team keeps its meeting; they hold their
  /// start (standby plan, no revision) and are out of the team again.
  std::vector<std::uint32_t> deferred_ids;
  double planned_min_separation_m = 0.0;     ///< synchronised straight-line bound from the current positions
  bool separation_ok = true;                 ///< bound >= the safety distance (or < 2 vehicles)
};

class CatchReplanner {
 public:
  /// Vehicles 0..n-1, present but for `joining_later` (ids: they fly
  /// standby_plan until add()); revision 1 is plan_catch at t0 (made by the
  /// caller with the same ids).
  CatchReplanner(const ReplannerConfig& config, std::size_t n_vehicles,
                 const std::vector<std::uint32_t>& joining_later = {});

  /// A target fix z_w taken at time t.
  void on_fix(double t, const Eigen::Vector3d& z_w) { estimator_.update(t, z_w); }
  /// Vehicle `id` is gone (lost) / is (back) in the team. Either makes the
  /// next due() true. Ids >= the vehicle count are ignored. Only the revision
  /// after a join moves a meeting that cannot be made by t_b to a later time
  /// (late_ids: joiners only; it meets the formation on its circle slot when
  /// the mission circles after t_b). A join the team itself cannot re-space
  /// for by t_b is deferred (deferred_ids): the team keeps its meeting.
  /// Timed and loss revisions keep t_b for everyone not already late.
  void remove(std::uint32_t id);
  void add(std::uint32_t id);

  /// True at step k when a revision is due (RevisionSchedule::due).
  bool due(std::uint64_t k) const { return schedule_.due(k); }
  /// The next revision at step k from the current positions (index = id; only
  /// the present vehicles' are read). Throws std::invalid_argument when no
  /// vehicle is present.
  Revision replan(std::uint64_t k, const std::vector<Eigen::Vector3d>& positions_by_id);

  /// The target position predicted at t_b (the mission's target before any fix).
  Eigen::Vector3d predicted_target() const;
  const TargetEstimator& estimator() const { return estimator_; }
  bool present(std::uint32_t id) const { return id < present_.size() && present_[id] != 0; }
  /// The last revision gave vehicle `id` a meeting after t_b.
  bool late(std::uint32_t id) const { return id < late_.size() && late_[id] != 0; }
  std::uint32_t plan_id() const { return schedule_.plan_id(); }

 private:
  ReplannerConfig config_;
  TargetEstimator estimator_;
  std::vector<char> present_;
  std::vector<char> late_;  ///< per id: its meeting is after t_b (kept by later revisions)
  RevisionSchedule schedule_;
  std::vector<std::uint32_t> joining_;  ///< vehicles that joined since the last revision
};

}  // namespace kairos::plan
