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
PlanResult plan_track(const TrackMission& mission, std::size_t n_vehicles);

/// Ring radius so that neighbouring slots are >= min_spacing apart (chord).
double ring_radius_for(std::size_t n, double requested_m, double min_spacing_m);

}  // namespace kairos::plan
