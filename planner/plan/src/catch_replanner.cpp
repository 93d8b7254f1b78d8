#include "kairos/plan/catch_replanner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kairos::plan {

CatchReplanner::CatchReplanner(const ReplannerConfig& config, std::size_t n, const std::vector<std::uint32_t>& joining_later)
    : config_(config), estimator_(config.estimator), present_(n, 1), late_(n, 0), schedule_(schedule_of(config)) {
  if (!(config.dt_s > 0.0)) throw std::invalid_argument("replanner: dt must be positive");
  for (std::uint32_t id : joining_later) {
    if (id >= n) throw std::invalid_argument("replanner: joining vehicle " + std::to_string(id) + " does not exist");
    present_[id] = 0;
  }
}

void CatchReplanner::remove(std::uint32_t id) {
  if (id < present_.size() && present_[id]) {
    present_[id] = 0;
    schedule_.team_changed();
  }
}

void CatchReplanner::add(std::uint32_t id) {
  if (id < present_.size() && !present_[id]) {
    present_[id] = 1;
    schedule_.team_changed();
    joining_.push_back(id);
  }
}

RevisionSchedule schedule_of(const ReplannerConfig& config) {
  return RevisionSchedule(config.every_steps, config.dt_s, config.mission.t_b_s, config.freeze_s);
}

Eigen::Vector3d CatchReplanner::predicted_target() const {
  return estimator_.initialised() ? estimator_.position_at(std::max(config_.mission.t_b_s, estimator_.last_fix_s()))
                                  : config_.mission.target_w;
}

Revision CatchReplanner::replan(std::uint64_t k, const std::vector<Eigen::Vector3d>& positions_by_id) {
  if (positions_by_id.size() < present_.size()) throw std::invalid_argument("replanner: one position per vehicle id needed");
  const auto is_joining = [&](std::uint32_t id) { return std::find(joining_.begin(), joining_.end(), id) != joining_.end(); };
  const auto plan_for_present = [&] {
    CatchReplan at;
    at.t_now_s = static_cast<double>(k) * config_.dt_s;
    at.target_w = predicted_target();
    // Only a joiner may meet later than t_b: the team already flying was
    // planned for t_b and a timed or loss revision keeps it for everyone.
    at.move_infeasible = false;
    at.step_s = config_.dt_s;
    for (std::uint32_t id = 0; id < present_.size(); ++id)
      if (present_[id]) {
        at.ids.push_back(id);
        at.positions_w.push_back(positions_by_id[id]);
        // A late vehicle stays late: a timed revision must not pull its
        // meeting back to a t_b it cannot make.
        at.already_late.push_back(late_[id] || is_joining(id));
      }
    if (at.ids.empty()) throw std::invalid_argument("replanner: no vehicle left to plan for");
    return at;
  };
  // After t_b the meeting is over: a re-plan then keeps t_b in the past and
  // only moves the points (replan_catch starts each phase at t_now).
  CatchReplan at = plan_for_present();
  CatchReplanResult r = replan_catch(config_.mission, at);
  Revision rev;
  if (!joining_.empty()) {
    // A team member out of reach of its re-spaced slot by t_b: re-spacing
    // for the joiners would break the team's meeting (or have it re-spaced
    // mid-catch). The joiners wait out instead and the team keeps t_b.
    bool team_ok = true;
    for (std::size_t i = 0; i < at.ids.size(); ++i)
      if (!is_joining(at.ids[i]) && !late_[at.ids[i]]) {
        const VehiclePlan& vp = r.plans.vehicles[i];
        const double need = min_tbg_window_s((vp.contact_w - at.positions_w[i]).norm(), config_.mission.accel_max_mps2);
        team_ok = team_ok && at.t_now_s + need <= config_.mission.t_b_s;
      }
    if (!team_ok) {
      for (std::uint32_t id : joining_) {
        present_[id] = 0;
        rev.deferred_ids.push_back(id);
      }
      joining_.clear();
      at = plan_for_present();
      r = replan_catch(config_.mission, at);
    }
  }
  joining_.clear();
  rev.plan_id = schedule_.made();
  rev.t_s = at.t_now_s;
  rev.target_w = at.target_w;
  rev.planned_min_separation_m = r.plans.planned_min_separation_m;
  rev.separation_ok = at.ids.size() < 2 || r.plans.planned_min_separation_m >= config_.mission.safety_distance_m;
  for (std::size_t i = 0; i < at.ids.size(); ++i) {
    r.plans.vehicles[i].plan_id = rev.plan_id;
    late_[at.ids[i]] = r.late_meeting[i];
    if (r.late_meeting[i]) rev.late_ids.push_back(at.ids[i]);
  }
  rev.plans = std::move(r.plans.vehicles);
  return rev;
}

}  // namespace kairos::plan
