// Missions: from a scenario's task and the vehicles' initial positions to one
// VehiclePlan per vehicle. Pure: no I/O.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "kairos/plan/trajectory.hpp"

namespace kairos::plan {

/// Cooperative catch (paper section V-A): every vehicle reaches its own
/// contact point on a horizontal ring around `target_w` at exactly t_b, then
/// (optionally) a second TBG phase brings it onto a circle around the target.
struct CatchMission {
  Eigen::Vector3d target_w = Eigen::Vector3d(1.0, 1.0, 1.0);  ///< p*, the balloon [m]
  double t0_s = 0.0;             ///< start of the first TBG window [s]
  double t_b_s = 5.0;            ///< meeting time [s]
  double ring_radius_m = 0.25;   ///< requested contact ring radius [m] (grown if needed)
  double safety_distance_m = 0.3;  ///< vehicles never closer than this [m]
  /// Spacing margin: contact points and circle slots are at least
  /// margin * safety_distance apart, so that tracking errors and the CAPT
  /// bound (synchronised straight lines keep >= that spacing / sqrt(2) when
  /// starts are as far apart) leave the safety distance intact.
  double spacing_margin = 1.5;
  double ring_phase_rad = 3.14159265358979323846;  ///< angle of vehicle slot 0 on the ring
  double yaw_ref_rad = 0.0;
  /// After t_b: circle around the target (paper: radius 0.5 m, 1 rad/s).
  bool circle_after = true;
  double circle_radius_m = 0.5;
  double circle_rate_radps = 1.0;  ///< at circle_radius_m; a grown circle keeps the speed

  double circle_capture_s = 3.0;  ///< length of the second TBG window [s]
  /// Largest reference acceleration a re-plan may ask of a vehicle [m/s^2]:
  /// a contact point it cannot reach by t_b within it moves to a later meeting.
  /// The airframe's envelope bounds it (scenario: m (g + a) within the thrust
  /// the airframe and the controller give; see scenario/src/sim.cpp).
  double accel_max_mps2 = 4.0;
};

/// Track one reference trajectory per vehicle (helix, loops): vehicle i flies
/// `orbit` shifted by i * formation_offset_w, TBG window [t0, t_b].
struct TrackMission {
  OrbitSpec orbit;
  double t0_s = 0.0;
  double t_b_s = 3.0;
  double yaw_ref_rad = 0.0;
  Eigen::Vector3d formation_offset_w = Eigen::Vector3d(0.0, 0.0, 0.0);
};

struct PlanResult {
  std::vector<VehiclePlan> vehicles;   ///< index = vehicle id
  double ring_radius_m = 0.0;          ///< contact ring radius actually used
  double circle_radius_m = 0.0;        ///< circle radius actually used
  double planned_min_separation_m = 0.0;  ///< synchronised straight-line bound (catch), inf for N = 1
};

/// Contact points on the ring (slot j at ring_phase + 2 pi j / N) assigned by
/// minimum sum of squared distances (CAPT).
PlanResult plan_catch(const CatchMission& mission, const std::vector<Eigen::Vector3d>& initial_positions_w);
/// The same with the vehicles `joining_later` (ids) out of the team: the ring
/// is spaced and assigned for the others only; each of those gets
/// standby_plan() until a revision makes it join. Throws std::invalid_argument
/// when no vehicle is left for t0 or an id is out of range.
PlanResult plan_catch(const CatchMission& mission, const std::vector<Eigen::Vector3d>& initial_positions_w,
                      const std::vector<std::uint32_t>& joining_later);

/// A vehicle waiting to join the catch: it hovers where it starts (its own
/// pilot holds `start_w`; no contact point, not in the ring or the CAPT
/// bound). Its one phase has the mission's TBG window [t0, t_b], the one the
/// team flies, so that the revision that makes it join is an ordinary
/// revision of that window (agent::Pilot::replan keeps the window flown: no
/// jump in S, and the error's TBG still ends at t_b). contact_w is the start.
VehiclePlan standby_plan(const CatchMission& mission, std::uint32_t vehicle_id, const Eigen::Vector3d& start_w);
PlanResult plan_track(const TrackMission& mission, std::size_t n_vehicles);

/// A re-plan of a running catch at time t_now_s: the vehicles present (their
/// ids and current positions) and where the target will be at t_b.
struct CatchReplan {
  double t_now_s = 0.0;
  Eigen::Vector3d target_w = Eigen::Vector3d::Zero();  ///< predicted target position at t_b [m]
  std::vector<std::uint32_t> ids;                      ///< vehicles present
  std::vector<Eigen::Vector3d> positions_w;            ///< their current positions [m]
  /// Move a meeting that accel_max_mps2 cannot make by t_b (false: keep t_b
  /// for everyone, as the initial plan does: the scenario asked for it).
  bool move_infeasible = true;
  /// Per vehicle (ids order; empty: none): an earlier revision already moved
  /// its meeting after t_b. Its meeting is again its earliest one from here
  /// (never pulled back to a t_b it cannot make), whatever move_infeasible says.
  std::vector<char> already_late;
  /// > 0: a moved meeting is rounded up to a multiple of this [s] (the
  /// control step), so that it falls on a sample and is never earlier than
  /// the envelope allows.
  double step_s = 0.0;
};

/// The plans of a re-plan: contact points re-spaced on the ring around
/// target_w for the vehicles present, assigned by minimum sum of squares from
/// their current positions; each first phase starts at t_now_s and its TBG
/// window ends at the mission's absolute t_b (the time scale shrinks, the
/// arrival time holds). A vehicle that cannot reach its contact point by t_b
/// within accel_max_mps2 (see min_tbg_window_s) gets the earliest feasible
/// meeting instead (its first phase ends later; late_meeting in the result).
/// Every circle slot keeps t_b as its time reference, a late vehicle's too,
/// so that the slots stay evenly spaced around the target whoever is late.
/// PlanResult::vehicles is in `ids` order. plan_catch is the re-plan at t0
/// from the initial positions.
struct CatchReplanResult {
  PlanResult plans;
  std::vector<char> late_meeting;  ///< per vehicle: t_b could not be met
};
CatchReplanResult replan_catch(const CatchMission& mission, const CatchReplan& at);

/// Shortest TBG window [s] in which the position reference moves `distance_m`
/// from rest to rest with peak acceleration at most accel_max_mps2: the
/// reference follows the TBG's quintic chi of (63) (the re-plan's transition,
/// agent::Pilot::replan), whose second derivative peaks at 10/sqrt(3) per
/// window^2, so T = sqrt(10/sqrt(3) d / a_max). Exact for a reference at rest
/// at the re-plan (a hovering joiner, the SMC's hold reference); a moving one
/// (Lee's path) needs its velocity's share besides. (The TBG's exponent
/// 1 + eps shapes the error slightly differently; eps <= 0.1 changes the peak
/// by a few per cent.)
double min_tbg_window_s(double distance_m, double accel_max_mps2);

/// Ring radius so that neighbouring slots are >= min_spacing apart (chord).
double ring_radius_for(std::size_t n, double requested_m, double min_spacing_m);

}  // namespace kairos::plan
