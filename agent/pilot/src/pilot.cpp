#include "kairos/agent/pilot.hpp"

#include <utility>

namespace kairos::agent {

Pilot::Pilot(const control::ControllerParams& params, plan::VehiclePlan plan)
    : controller_(params), plan_(std::move(plan)) {}

control::Reference Pilot::reference_at(const plan::VehiclePlan& plan, double t) {
  control::Reference r;
  r.yaw_rad = plan.yaw_ref_rad;
  if (plan.phases.empty()) return r;
  const std::size_t k = plan.active_phase(t);
  const plan::Phase& ph = plan.phases[k];
  const plan::RefSample s = plan::sample(ph.orbit, t);
  r.p_w = s.p_w;
  r.v_w = s.v_w;
  r.phase = static_cast<std::uint32_t>(k);
  r.phase_start_s = ph.t_start_s;
  r.tbg_end_s = ph.t_tbg_end_s;
  return r;
}

core::Command Pilot::update(double t, double dt, const core::VehicleState& measured) {
  return controller_.update(t, dt, measured, reference_at(plan_, t));
}

}  // namespace kairos::agent
