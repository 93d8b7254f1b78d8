// Reference trajectories the position loop tracks, and the plan phases that
// schedule them. One general form covers every mission kairos flies:
//
//   xi_d(t) = c + r(t) (cos th(t) a + sin th(t) b) + climb (t - t_ref) (a x b)
//   r(t)    = radius + radius_rate (t - t_ref)
//
// * hold (regulation to a point):      radius = 0, radius_rate = 0, climb = 0
// * circle (paper section V-A):        a = e_x, b = e_y, rate = 1 rad/s
// * ascending helix (section V-B):     radius_rate > 0, climb > 0
// * vertical loop (section V-B):       a = -e_z (bottom of the loop at th = 0),
//                                      b = e_y (y-z plane) or e_x (x-z plane)
//
// The angle th(t) = phase0 + rate (t - t_ref) when `turns` is 0 (endless).
// When turns > 0 the angular rate ramps from 0 up to `rate` over `ramp_s`
// (quintic smoothstep, so th is C^3), holds, ramps down, and th stops after
// exactly 2 pi turns; before t_ref th = phase0.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace kairos::plan {

struct OrbitSpec {
  Eigen::Vector3d center_w = Eigen::Vector3d::Zero();   ///< c [m]
  Eigen::Vector3d axis_a_w = Eigen::Vector3d::UnitX();  ///< a, unit [-]
  Eigen::Vector3d axis_b_w = Eigen::Vector3d::UnitY();  ///< b, unit, orthogonal to a [-]
  double radius_m = 0.0;
  double radius_rate_mps = 0.0;
  double rate_radps = 0.0;
  double phase0_rad = 0.0;
  double climb_mps = 0.0;
  double t_ref_s = 0.0;
  double turns = 0.0;   ///< 0: endless; > 0: number of full turns, then stop
  double ramp_s = 0.0;  ///< rate ramp duration when turns > 0 [s]
};

/// Position, velocity, acceleration and jerk of the reference at one time (world).
struct RefSample {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d j_w = Eigen::Vector3d::Zero();
};

/// A point held still.
OrbitSpec hold_at(const Eigen::Vector3d& p_w);

/// Sample an orbit at time t (closed form, no state).
RefSample sample(const OrbitSpec& orbit, double t);

/// A minimum-jerk transition onto an orbit, for controllers that track a
/// smooth path instead of a TBG window (Lee SE(3)): over [t0, t1] the
/// reference is orbit(t) + d(t), where d is the quintic (the minimum-jerk
/// polynomial) with d, d', d'' at t0 equal to the start's offset from the
/// orbit and d = d' = d'' = 0 at t1. The path therefore starts at the given
/// position, velocity and acceleration and joins the orbit at t1 with equal
/// position, velocity and acceleration (jerk may jump there). For a hold
/// orbit it is the minimum-jerk path from the start to the point.
struct Transition {
  double t0_s = 0.0;
  double t1_s = 0.0;  ///< <= t0_s: no transition (the orbit itself)
  std::array<Eigen::Vector3d, 6> c{};  ///< d(t) = sum_i c[i] (t - t0)^i
};

/// The transition that starts from `from` at t0 and joins `orbit` at t1.
Transition transition_onto(const OrbitSpec& orbit, double t0_s, double t1_s, const RefSample& from);

/// The orbit with the transition added while t is in [t0, t1).
RefSample sample(const OrbitSpec& orbit, const Transition& transition, double t);

/// One phase of a plan: from t_start_s the vehicle tracks `orbit`; the
/// position TBG of this phase runs over [t_start_s, t_tbg_end_s] (the paper's
/// t0..t_b), after which the constant gains apply. A phase lasts until the
/// next one starts.
struct Phase {
  double t_start_s = 0.0;
  double t_tbg_end_s = 0.0;
  OrbitSpec orbit;
};

/// Everything one vehicle needs to fly its share of a mission.
struct VehiclePlan {
  std::uint32_t vehicle_id = 0;
  std::uint32_t plan_id = 1;  ///< plan revision (wire Plan.plan_id), unitless: a higher one supersedes a lower
  Eigen::Vector3d contact_w = Eigen::Vector3d::Zero();  ///< where it must be at t_b [m]
  double yaw_ref_rad = 0.0;                              ///< heading reference
  std::vector<Phase> phases;                             ///< in time order, at least one

  /// Index of the phase active at t (the last with t_start_s <= t; 0 before the first).
  std::size_t active_phase(double t) const;
  /// End of the last TBG window: "after t_b" in the metrics means after this.
  double last_tbg_end_s() const;
};

}  // namespace kairos::plan
