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
//
// Re-planning (replan()): a newer plan revision is adopted at t_now without a
// jump. The reference becomes a minimum-jerk transition from the reference's
// own position, velocity and acceleration at t_now onto the new plan's orbit,
// joining it at the same absolute t_b (the end of that phase's TBG window),
// for both controllers. For a hold orbit (the catch's contact point) the
// transition is p_new + (p_old - p_new)(1 - chi(t)) with chi the TBG's quintic
// over [t_now, t_b] (tbg.hpp, (62)-(63)): a new TBG window whose time scale is
// the shrunk t_b - t_now. The SMC's position TBG gain rho(t) (63) of the window
// being flown is kept (the same t_b), so the error xi_e = xi - xi_d and its
// rate, hence S (48), S_d (49), S_q (47), sigma (46), S_r (50) and u (51), are
// continuous at the switch; Lee's e_x, e_v, a_d and so F_d are continuous.
// DEPARTURE: the paper has no re-planning; restarting its TBG at t_now, i.e.
// (49) with S_d = S(t_now) and rho(t_now) = 0 (chi'(t0) = 0 in (63)), would
// drop the approach velocity within 1/k; here the target's move goes into the
// reference instead, shaped by the TBG's chi, and the error's TBG runs on, so
// (64) still holds for the error at the (unchanged) t_b.
// See docs/controllers.md, "Re-planning".
#pragma once

#include <cstddef>
#include <cstdint>

#include "kairos/control/vehicle_controller.hpp"
#include "kairos/core/state.hpp"
#include "kairos/plan/mission.hpp"
#include "kairos/plan/trajectory.hpp"

namespace kairos::agent {

/// The shortest transition a re-plan starts: when the new plan's window ends
/// sooner, the transition is stretched to this length (the arrival is late
/// by the difference instead of demanding more than the airframe gives).
struct ReplanLimits {
  /// Largest reference acceleration of the transition [m/s^2], > 0: the
  /// window needs at least plan::min_tbg_window_s(offset, accel_max_mps2).
  /// Default: the planner's (plan::CatchMission::accel_max_mps2), which has
  /// already moved a meeting the vehicle cannot make (plan::replan_catch).
  double accel_max_mps2 = plan::CatchMission{}.accel_max_mps2;
  /// Floor of the window [s], > 0: 100 steps at 1 kHz, so that a
  /// millimetre correction does not become a one-step reference kick.
  double min_window_s = 0.1;
};

class Pilot {
 public:
  Pilot(const control::ControllerConfig& config, plan::VehiclePlan plan, ReplanLimits limits = {});
  /// The SMC + TBG with these parameters.
  Pilot(const control::ControllerParams& smc, plan::VehiclePlan plan, ReplanLimits limits = {});

  /// The command answering the measured state of step k at t = k dt.
  core::Command update(double t, double dt, const core::VehicleState& measured);

  /// Adopts a newer plan revision at t_now (call it before the update() of
  /// that step). Returns false and changes nothing when plan.plan_id <=
  /// plan_id(). The phase of `plan` active at t_now is flown from t_now along
  /// a transition from the current reference (position, velocity,
  /// acceleration; before the first update() there is none and the plan is
  /// simply adopted) onto its orbit, joining it at its t_tbg_end_s. When less
  /// than the window ReplanLimits asks for is left (also when t_now >=
  /// t_tbg_end_s, e.g. a circle re-centred after its window) it joins that
  /// window's length after t_now instead. Later phases of `plan` start at
  /// their own t_start_s. The controller keeps its position TBG window, so the
  /// switch has no jump (see the file comment). Throws std::invalid_argument
  /// for a plan without phases or for another vehicle.
  bool replan(double t_now, const core::VehicleState& measured, plan::VehiclePlan plan);

  /// Revision of the plan flown (plan::VehiclePlan::plan_id).
  std::uint32_t plan_id() const { return plan_.plan_id; }
  /// Sim time [s] the plan flown was adopted by replan(); -1 for the first plan.
  double switched_t_s() const { return switched_t_s_; }

  const plan::VehiclePlan& plan() const { return plan_; }
  const control::VehicleController& controller() const { return controller_; }
  /// The reference given to the controller by the last update().
  const control::Reference& last_reference() const { return last_ref_; }

  /// The plan's reference at time t: the active phase's orbit and TBG window
  /// (what the SMC tracks when no revision was adopted; the metrics use it too).
  static control::Reference reference_at(const plan::VehiclePlan& plan, double t);

 private:
  // The reference path at t: the flown phase's orbit plus the transition.
  plan::RefSample path(double t) const;

  control::VehicleController controller_;
  plan::VehiclePlan plan_;
  ReplanLimits limits_;
  control::Reference last_ref_;
  bool started_ = false;    // update() has run
  std::size_t phase_ = 0;   // index in plan_ of the phase flown
  // Reference::phase given to the controller: counts phase changes (a new
  // position TBG window), not revisions (which keep the window flown).
  std::uint32_t segment_ = 0;
  double gain_t0_s_ = 0.0, gain_tb_s_ = 0.0;  // the position TBG window flown
  bool has_transition_ = false;  // Lee: always; SMC: after a revision until the phase changes
  plan::Transition transition_;  // onto plan_.phases[phase_].orbit
  double switched_t_s_ = -1.0;
};

}  // namespace kairos::agent
