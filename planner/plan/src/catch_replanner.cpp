#include "kairos/plan/catch_replanner.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kairos::plan {

CatchReplanner::CatchReplanner(const ReplannerConfig& config, std::size_t n, const std::vector<std::uint32_t>& joining_later)
    : config_(config), estimator_(config.estimator), present_(n, 1), late_(n, 0) {
  if (!(config.dt_s > 0.0)) throw std::invalid_argument("replanner: dt must be positive");
  for (std::uint32_t id : joining_later) {
    if (id >= n) throw std::invalid_argument("replanner: joining vehicle " + std::to_string(id) + " does not exist");
    present_[id] = 0;
  }
}

void CatchReplanner::remove(std::uint32_t id) {
  if (id < present_.size() && present_[id]) {
    present_[id] = 0;
    team_changed_ = true;
  }
}

void CatchReplanner::add(std::uint32_t id) {
  if (id < present_.size() && !present_[id]) {
    present_[id] = 1;
    team_changed_ = true;
    joined_ = true;
  }
}

bool CatchReplanner::due(std::uint64_t k) const {
  if (team_changed_) return true;
  if (config_.every_steps == 0 || k == 0 || k % config_.every_steps != 0) return false;
  const double t = static_cast<double>(k) * config_.dt_s;
  return t <= config_.mission.t_b_s - config_.freeze_s;
}

Eigen::Vector3d CatchReplanner::predicted_target() const {
  return estimator_.initialised() ? estimator_.position_at(std::max(config_.mission.t_b_s, estimator_.last_fix_s()))
                                  : config_.mission.target_w;
}

Revision CatchReplanner::replan(std::uint64_t k, const std::vector<Eigen::Vector3d>& positions_by_id) {
  if (positions_by_id.size() < present_.size()) throw std::invalid_argument("replanner: one position per vehicle id needed");
  CatchReplan at;
  at.t_now_s = static_cast<double>(k) * config_.dt_s;
  at.target_w = predicted_target();
  // Only a joiner's revision may move a meeting: the team already flying was
  // planned for t_b and a timed or loss revision keeps it for everyone.
  at.move_infeasible = joined_;
  at.step_s = config_.dt_s;
  for (std::uint32_t id = 0; id < present_.size(); ++id)
    if (present_[id]) {
      at.ids.push_back(id);
      at.positions_w.push_back(positions_by_id[id]);
      // A late vehicle stays late: a timed revision must not pull its
      // meeting back to a t_b it cannot make.
      at.already_late.push_back(late_[id]);
    }
  if (at.ids.empty()) throw std::invalid_argument("replanner: no vehicle left to plan for");
  // After t_b the meeting is over: a re-plan then keeps t_b in the past and
  // only moves the points (replan_catch starts each phase at t_now).
  CatchReplanResult r = replan_catch(config_.mission, at);
  team_changed_ = false;
  joined_ = false;
  ++plan_id_;
  Revision rev;
  rev.plan_id = plan_id_;
  rev.t_s = at.t_now_s;
  rev.target_w = at.target_w;
  rev.planned_min_separation_m = r.plans.planned_min_separation_m;
  rev.separation_ok = at.ids.size() < 2 || r.plans.planned_min_separation_m >= config_.mission.safety_distance_m;
  for (std::size_t i = 0; i < at.ids.size(); ++i) {
    r.plans.vehicles[i].plan_id = plan_id_;
    late_[at.ids[i]] = r.late_meeting[i];
    if (r.late_meeting[i]) rev.late_ids.push_back(at.ids[i]);
  }
  rev.plans = std::move(r.plans.vehicles);
  return rev;
}

}  // namespace kairos::plan
