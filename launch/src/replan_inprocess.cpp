#include "replan_inprocess.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kairos::launch {

InprocessReplan::InprocessReplan(const scenario::Scenario& s, std::size_t n, const plan::PlanResult& initial,
                                 record::Recorder& recorder, const std::string& out_dir)
    : recorder_(recorder) {
  if (!s.replans()) return;
  planner_.emplace(scenario::replanner_config(s), n, scenario::joining_ids(s, n));
  for (const scenario::Fault& f : scenario::faults_for(s, n))
    faults_.emplace_back(scenario::step_at(s, f.lost_at_s), f.vehicle);
  for (const scenario::Join& j : scenario::joins_for(s, n))
    joins_.emplace_back(scenario::step_at(s, j.at_s), j.vehicle);
  t_b_s_ = s.catch_mission.t_b_s;
  accel_max_mps2_ = s.catch_mission.accel_max_mps2;
  if (s.target.moving()) recorder_.follow_target(s.catch_mission.target_w);
  positions_.resize(n);
  if (out_dir.empty()) return;
  target_csv_ = std::fopen((out_dir + "/target.csv").c_str(), "w");
  revisions_csv_ = std::fopen((out_dir + "/revisions.csv").c_str(), "w");
  if (!target_csv_ || !revisions_csv_) throw std::runtime_error("cannot write target.csv / revisions.csv in " + out_dir);
  std::fputs("step,t_s,true_x,true_y,true_z,fix_x,fix_y,fix_z,est_x,est_y,est_z\n", target_csv_);
  std::fputs("step,t_s,plan_id,vehicle,contact_x,contact_y,contact_z,target_x,target_y,target_z,late,meeting_t_s\n",
             revisions_csv_);
  // The team's first plan; a joiner's standby plan has no contact point.
  for (const plan::VehiclePlan& vp : initial.vehicles)
    if (planner_->present(vp.vehicle_id))
      std::fprintf(revisions_csv_, "0,0,%u,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,0,%.9g\n", vp.plan_id, vp.vehicle_id,
                   vp.contact_w.x(), vp.contact_w.y(), vp.contact_w.z(), s.catch_mission.target_w.x(),
                   s.catch_mission.target_w.y(), s.catch_mission.target_w.z(), vp.phases.front().t_tbg_end_s);
}

InprocessReplan::~InprocessReplan() {
  if (target_csv_) std::fclose(target_csv_);
  if (revisions_csv_) std::fclose(revisions_csv_);
}

void InprocessReplan::step(std::uint64_t k, world::World& world, std::vector<agent::Pilot>& pilots) {
  if (!planner_) return;
  const double t = world.time_s();
  for (const auto& [at, id] : faults_)
    if (at == k) {
      world.stop_motors(id);
      removed_.resize(pilots.size(), 0);
      removed_[id] = 1;
      recorder_.remove(id);
      planner_->remove(id);
    }
  for (const auto& [at, id] : joins_)
    if (at == k) {
      recorder_.join(id, t);
      planner_->add(id);
      std::fprintf(stderr, "kairos: t = %.3f s: vehicle %u joins the team\n", t, id);
    }
  const Eigen::Vector3d& truth_target = world.target().position();
  recorder_.target_at(truth_target);
  if (const auto z = world.measure_target()) {
    planner_->on_fix(t, *z);
    if (target_csv_) {
      const Eigen::Vector3d e = planner_->estimator().position_at(t);
      std::fprintf(target_csv_, "%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<unsigned long long>(k),
                   t, truth_target.x(), truth_target.y(), truth_target.z(), z->x(), z->y(), z->z(), e.x(), e.y(), e.z());
    }
  }
  if (!planner_->due(k)) return;
  for (std::size_t i = 0; i < positions_.size(); ++i) positions_[i] = world.truth(i).p_w;
  const plan::Revision rev = planner_->replan(k, positions_);
  const auto& measured = world.measured();
  for (const plan::VehiclePlan& vp : rev.plans) {
    const std::uint32_t id = vp.vehicle_id;
    const bool late = std::find(rev.late_ids.begin(), rev.late_ids.end(), id) != rev.late_ids.end();
    if (revisions_csv_)
      std::fprintf(revisions_csv_, "%llu,%.9g,%u,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g\n",
                   static_cast<unsigned long long>(k), t, vp.plan_id, id, vp.contact_w.x(), vp.contact_w.y(),
                   vp.contact_w.z(), rev.target_w.x(), rev.target_w.y(), rev.target_w.z(), late ? 1 : 0,
                   vp.phases.front().t_tbg_end_s);
    recorder_.revise(id, vp, rev.target_w, 0.0);
    recorder_.set_late(id, late);
    pilots[id].replan(t, measured[id], vp);
  }
  for (const plan::VehiclePlan& vp : rev.plans)
    if (std::find(rev.late_ids.begin(), rev.late_ids.end(), vp.vehicle_id) != rev.late_ids.end())
      std::fprintf(stderr,
                   "kairos: plan %u: vehicle %u cannot reach its contact point by t_b = %.3f s within %.3g m/s^2; "
                   "next feasible meeting at t = %.3f s\n",
                   rev.plan_id, vp.vehicle_id, t_b_s_, accel_max_mps2_, vp.phases.front().t_tbg_end_s);
  for (std::uint32_t id : rev.deferred_ids) {
    recorder_.join(id, -1.0);
    recorder_.set_late(id, true);
    std::fprintf(stderr,
                 "kairos: plan %u: vehicle %u joins too late: the team cannot re-space for it by t_b = %.3f s within "
                 "%.3g m/s^2; it stays out, holding its start\n",
                 rev.plan_id, id, t_b_s_, accel_max_mps2_);
  }
  if (!rev.separation_ok)
    std::fprintf(stderr, "kairos: plan %u: planned separation %.3f m below the safety distance\n", rev.plan_id,
                 rev.planned_min_separation_m);
}

}  // namespace kairos::launch
