// One vehicle's pilot: its plan plus its controller. Each sample it picks the
// plan phase active at t, samples that phase's reference and runs the
// controller once (zero-order hold over the step). Pure; the in-process
// runner and the kairos-agent process both use exactly this.
//
// The reference depends on the controller:
//   smc_tbg  the phase's orbit itself; the position TBG of the phase's window
//            makes the error converge at its end (paper section IV).
//   lee      a smooth path: over each phase's window a minimum-jerk
//            transition (plan::Transition) from where the reference was (the
//            measured state at the first step) onto the phase's orbit,
//            joining it at the window's end (t_b for the catch's contact
//            point), with acceleration and jerk for the feed-forward.
#pragma once

#include <cstddef>

#include "kairos/control/vehicle_controller.hpp"
#include "kairos/core/state.hpp"
#include "kairos/plan/trajectory.hpp"

namespace kairos::agent {

class Pilot {
 public:
  Pilot(const control::ControllerConfig& config, plan::VehiclePlan plan);
  /// The SMC + TBG with these parameters.
  Pilot(const control::ControllerParams& smc, plan::VehiclePlan plan);

  /// The command answering the measured state of step k at t = k dt.
  core::Command update(double t, double dt, const core::VehicleState& measured);

  /// A new plan revision at t_now: false (and ignored) when plan.plan_id is
  /// not above the one held; else a new TBG phase from the current state.
  // replaced by h/replana
  bool replan(double t_now, const core::VehicleState& measured, plan::VehiclePlan plan);
  std::uint32_t plan_id() const { return plan_.plan_id; }

  const plan::VehiclePlan& plan() const { return plan_; }
  const control::VehicleController& controller() const { return controller_; }
  /// The reference given to the controller by the last update().
  const control::Reference& last_reference() const { return last_ref_; }

  /// The plan's reference at time t: the active phase's orbit and TBG window
  /// (what the SMC tracks; the metrics use it too).
  static control::Reference reference_at(const plan::VehiclePlan& plan, double t);

 private:
  control::Reference smooth_reference(double t, const core::VehicleState& measured, control::Reference r);

  control::VehicleController controller_;
  plan::VehiclePlan plan_;
  control::Reference last_ref_;
  // Lee's path: the transition of the active phase (and which phase it is).
  bool has_transition_ = false;
  std::size_t transition_phase_ = 0;
  plan::Transition transition_;
};

}  // namespace kairos::agent
