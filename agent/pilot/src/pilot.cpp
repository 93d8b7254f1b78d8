#include "kairos/agent/pilot.hpp"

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

Pilot::Pilot(const control::ControllerConfig& config, plan::VehiclePlan plan)
    : controller_(config), plan_(std::move(plan)) {}

Pilot::Pilot(const control::ControllerParams& smc, plan::VehiclePlan plan) : Pilot(smc_config(smc), std::move(plan)) {}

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

control::Reference Pilot::smooth_reference(double t, const core::VehicleState& measured, control::Reference r) {
  if (plan_.phases.empty()) return r;
  const std::size_t k = r.phase;
  if (!has_transition_ || k != transition_phase_) {
    // Start where the reference is now: the previous phase's path at t, or
    // the measured state (at rest in acceleration) on the first step.
    plan::RefSample from;
    if (has_transition_) {
      from = plan::sample(plan_.phases[transition_phase_].orbit, transition_, t);
    } else {
      from.p_w = measured.p_w;
      from.v_w = measured.v_w;
    }
    transition_ = plan::transition_onto(plan_.phases[k].orbit, t, plan_.phases[k].t_tbg_end_s, from);
    transition_phase_ = k;
    has_transition_ = true;
  }
  const plan::RefSample s = plan::sample(plan_.phases[k].orbit, transition_, t);
  r.p_w = s.p_w;
  r.v_w = s.v_w;
  r.a_w = s.a_w;
  r.j_w = s.j_w;
  return r;
}

// replaced by h/replana: the new plan's phases replace the held ones; when
// the held first phase is the active one and the new first phase ends at the
// same t_b, the new one keeps its start (the same TBG window and phase index,
// so the controller tracks the moved point without restarting its TBG).
bool Pilot::replan(double t_now, const core::VehicleState&, plan::VehiclePlan plan) {
  if (plan.plan_id <= plan_.plan_id || plan.phases.empty()) return false;
  if (!plan_.phases.empty() && plan_.active_phase(t_now) == 0 &&
      plan.phases.front().t_tbg_end_s == plan_.phases.front().t_tbg_end_s)
    plan.phases.front().t_start_s = plan_.phases.front().t_start_s;
  plan_ = std::move(plan);
  return true;
}

core::Command Pilot::update(double t, double dt, const core::VehicleState& measured) {
  control::Reference r = reference_at(plan_, t);
  if (controller_.type() == control::ControllerType::kLee) r = smooth_reference(t, measured, r);
  last_ref_ = r;
  return controller_.update(t, dt, measured, r);
}

}  // namespace kairos::agent
