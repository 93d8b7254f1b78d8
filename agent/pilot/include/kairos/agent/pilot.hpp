// One vehicle's pilot: its plan plus its controller. Each sample it picks the
// plan phase active at t, samples that phase's reference and runs the
// controller once (zero-order hold over the step). Pure; the in-process
// runner and the kairos-agent process both use exactly this.
#pragma once

#include "kairos/control/controller.hpp"
#include "kairos/core/state.hpp"
#include "kairos/plan/trajectory.hpp"

namespace kairos::agent {

class Pilot {
 public:
  Pilot(const control::ControllerParams& params, plan::VehiclePlan plan);

  /// The command answering the measured state of step k at t = k dt.
  core::Command update(double t, double dt, const core::VehicleState& measured);

  const plan::VehiclePlan& plan() const { return plan_; }
  const control::Controller& controller() const { return controller_; }

  /// The reference the controller tracks at time t (also used by metrics).
  static control::Reference reference_at(const plan::VehiclePlan& plan, double t);

 private:
  control::Controller controller_;
  plan::VehiclePlan plan_;
};

}  // namespace kairos::agent
