#include "kairos/agent/pilot.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace kairos::agent {

namespace {
control::ControllerConfig smc_config(const control::ControllerParams& smc) {
  control::ControllerConfig c;
  c.type = control::ControllerType::kSmcTbg;
  c.smc = smc;
  return c;
}
}  // namespace

Pilot::Pilot(const control::ControllerConfig& config, plan::VehiclePlan plan, ReplanLimits limits)
    : controller_(config), plan_(std::move(plan)), limits_(limits) {}

Pilot::Pilot(const control::ControllerParams& smc, plan::VehiclePlan plan, ReplanLimits limits)
    : Pilot(smc_config(smc), std::move(plan), limits) {}

control::Reference Pilot::reference_at(const plan::VehiclePlan& plan, double t) {
  control::Reference r;
  r.yaw_rad = plan.yaw_ref_rad;
  if (plan.phases.empty()) return r;
  const std::size_t k = plan.active_phase(t);
  const plan::Phase& ph = plan.phases[k];
  const plan::RefSample s = plan::sample(ph.orbit, t);
  r.p_w = s.p_w;
  r.v_w = s.v_w;
  r.a_w = s.a_w;
  r.j_w = s.j_w;
  r.phase = static_cast<std::uint32_t>(k);
  r.phase_start_s = ph.t_start_s;
  r.tbg_end_s = ph.t_tbg_end_s;
  return r;
}

plan::RefSample Pilot::path(double t) const {
  const plan::OrbitSpec& orbit = plan_.phases[phase_].orbit;
  return has_transition_ ? plan::sample(orbit, transition_, t) : plan::sample(orbit, t);
}

core::Command Pilot::update(double t, double dt, const core::VehicleState& measured) {
  if (plan_.phases.empty()) {
    last_ref_ = reference_at(plan_, t);
    return controller_.update(t, dt, measured, last_ref_);
  }
  const bool lee = controller_.type() == control::ControllerType::kLee;
  const std::size_t k = plan_.active_phase(t);
  if (!started_ || k != phase_) {
    // A new phase (or the first step): a new position TBG window. Lee's path
    // starts where the reference is now: the previous phase's path at t, or
    // the measured state (at rest in acceleration) on the first step.
    plan::RefSample from;
    if (started_) {
      from = path(t);
      ++segment_;
    } else {
      from.p_w = measured.p_w;
      from.v_w = measured.v_w;
    }
    phase_ = k;
    const plan::Phase& ph = plan_.phases[k];
    gain_t0_s_ = ph.t_start_s;
    gain_tb_s_ = ph.t_tbg_end_s;
    has_transition_ = lee;
    if (lee) transition_ = plan::transition_onto(ph.orbit, t, ph.t_tbg_end_s, from);
    started_ = true;
  }
  const plan::RefSample s = path(t);
  control::Reference& r = last_ref_;
  r.p_w = s.p_w;
  r.v_w = s.v_w;
  r.a_w = s.a_w;
  r.j_w = s.j_w;
  r.yaw_rad = plan_.yaw_ref_rad;
  r.phase = segment_;
  r.phase_start_s = gain_t0_s_;
  r.tbg_end_s = gain_tb_s_;
  return controller_.update(t, dt, measured, r);
}

bool Pilot::replan(double t_now, const core::VehicleState& measured, plan::VehiclePlan plan) {
  if (plan.plan_id <= plan_.plan_id) return false;
  if (plan.phases.empty())
    throw std::invalid_argument("re-plan " + std::to_string(plan.plan_id) + " of vehicle " +
                                std::to_string(plan.vehicle_id) + " has no phases");
  if (plan.vehicle_id != plan_.vehicle_id)
    throw std::invalid_argument("re-plan " + std::to_string(plan.plan_id) + " is for vehicle " +
                                std::to_string(plan.vehicle_id) + ", this pilot flies vehicle " +
                                std::to_string(plan_.vehicle_id));
  switched_t_s_ = t_now;
  if (!started_ || plan_.phases.empty()) {
    // Nothing flown yet: the revision simply is the plan (the first update() starts it).
    plan_ = std::move(plan);
    return true;
  }
  // Where the reference is now (position, velocity, acceleration): the path starts there.
  const plan::RefSample from = path(t_now);
  plan_ = std::move(plan);
  const std::size_t k = plan_.active_phase(t_now);
  const plan::Phase& ph = plan_.phases[k];
  // The arrival time holds (the phase's absolute t_tbg_end_s) unless the
  // window left is shorter than the airframe allows for this offset.
  const double offset_m = (from.p_w - plan::sample(ph.orbit, t_now).p_w).norm();
  const double need_s = std::max(limits_.min_window_s, plan::min_tbg_window_s(offset_m, limits_.accel_max_mps2));
  const double t_join = ph.t_tbg_end_s - t_now >= need_s ? ph.t_tbg_end_s : t_now + need_s;
  transition_ = plan::transition_onto(ph.orbit, t_now, t_join, from);
  has_transition_ = true;
  // The controller keeps its window (segment_, gain_t0_s_, gain_tb_s_): no
  // new position TBG window, so S (48) and S_d (49) carry on unchanged.
  phase_ = k;
  return true;
}

}  // namespace kairos::agent
