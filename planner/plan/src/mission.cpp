#include "kairos/plan/mission.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kairos/plan/assignment.hpp"

namespace kairos::plan {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double ring_radius_for(std::size_t n, double requested_m, double min_spacing_m) {
  if (n < 2) return requested_m;
  const double chord_radius = min_spacing_m / (2.0 * std::sin(kPi / static_cast<double>(n)));
  return std::max(requested_m, chord_radius);
}

double min_tbg_window_s(double distance_m, double accel_max_mps2) {
  return std::sqrt(10.0 / std::sqrt(3.0) * std::max(distance_m, 0.0) / accel_max_mps2);
}

namespace {
// The circle slot at `angle`: every slot turns together from t_b, so a late
// vehicle's is where it would be had it met on time.
OrbitSpec circle_slot(const CatchMission& m, const Eigen::Vector3d& target_w, double radius_m, double angle) {
  OrbitSpec c;
  c.center_w = target_w;
  c.axis_a_w = Eigen::Vector3d::UnitX();
  c.axis_b_w = Eigen::Vector3d::UnitY();
  c.radius_m = radius_m;
  // A circle grown for a large swarm keeps the configured circle's speed
  // (radius x rate), not its angular rate.
  c.rate_radps = m.circle_rate_radps * (m.circle_radius_m > 0 ? m.circle_radius_m / radius_m : 1.0);
  c.phase0_rad = angle;
  c.t_ref_s = m.t_b_s;
  return c;
}

// Peak acceleration of the transition from rest at p0 (t0) onto `orbit` at t1,
// sampled every 2 ms: the reference the pilot flies (transition_onto).
double transition_peak_accel(const OrbitSpec& orbit, const Eigen::Vector3d& p0, double t0, double t1) {
  RefSample from;
  from.p_w = p0;
  const Transition tr = transition_onto(orbit, t0, t1, from);
  double peak = 0.0;
  for (double t = t0; t <= t1; t += 2e-3) peak = std::max(peak, sample(orbit, tr, t).a_w.norm());
  return std::max(peak, sample(orbit, tr, t1).a_w.norm());
}

// The earliest end >= t_min (on the step grid) of a transition onto a moving
// orbit within accel_max: the orbit's own speed and turn add to the offset's
// share, so the window is searched, growing 1 % at a time.
double earliest_onto(const OrbitSpec& orbit, const Eigen::Vector3d& p0, double t0, double t_min, double accel_max,
                     double step_s) {
  double t1 = t_min;
  for (int i = 0; i < 400 && transition_peak_accel(orbit, p0, t0, t1) > accel_max; ++i) t1 = t0 + (t1 - t0) * 1.01;
  return step_s > 0.0 ? std::ceil(t1 / step_s) * step_s : t1;
}
}  // namespace

CatchReplanResult replan_catch(const CatchMission& m, const CatchReplan& at) {
  const std::vector<Eigen::Vector3d>& starts = at.positions_w;
  const std::size_t n = starts.size();
  if (n == 0) throw std::invalid_argument("catch mission: no vehicles");
  if (at.ids.size() != n) throw std::invalid_argument("catch re-plan: one id per position needed");
  if (!(m.t_b_s > m.t0_s)) throw std::invalid_argument("catch mission: t_b must be after t0");
  if (!at.already_late.empty() && at.already_late.size() != n)
    throw std::invalid_argument("catch re-plan: one already_late flag per vehicle needed");
  if ((at.move_infeasible || !at.already_late.empty()) && !(m.accel_max_mps2 > 0.0)) throw std::invalid_argument("catch mission: accel_max_mps2 must be > 0");
  CatchReplanResult result;
  PlanResult& out = result.plans;
  const double spacing = m.spacing_margin * m.safety_distance_m;
  out.ring_radius_m = n == 1 ? 0.0 : ring_radius_for(n, m.ring_radius_m, spacing);
  out.circle_radius_m = ring_radius_for(n, std::max(m.circle_radius_m, out.ring_radius_m), spacing);

  std::vector<Eigen::Vector3d> slots(n);
  std::vector<double> slot_angle(n);
  for (std::size_t j = 0; j < n; ++j) {
    slot_angle[j] = m.ring_phase_rad + 2.0 * kPi * static_cast<double>(j) / static_cast<double>(n);
    slots[j] = at.target_w + out.ring_radius_m * Eigen::Vector3d(std::cos(slot_angle[j]), std::sin(slot_angle[j]), 0.0);
  }
  const std::vector<std::size_t> assignment = assign_min_sum_squared(starts, slots);
  out.planned_min_separation_m =
      n < 2 ? std::numeric_limits<double>::infinity() : synchronized_min_separation(starts, slots, assignment);

  out.vehicles.resize(n);
  result.late_meeting.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    VehiclePlan& vp = out.vehicles[i];
    vp.vehicle_id = at.ids[i];
    vp.contact_w = slots[assignment[i]];
    vp.yaw_ref_rad = m.yaw_ref_rad;
    // The earliest meeting this vehicle can make from where it is now.
    double earliest = at.t_now_s + min_tbg_window_s((vp.contact_w - starts[i]).norm(), m.accel_max_mps2);
    if (at.step_s > 0.0 && earliest > m.t_b_s) earliest = std::ceil(earliest / at.step_s) * at.step_s;
    const bool may_move = at.move_infeasible || (i < at.already_late.size() && at.already_late[i]);
    const double t_meet = may_move ? std::max(m.t_b_s, earliest) : m.t_b_s;
    result.late_meeting[i] = t_meet > m.t_b_s ? 1 : 0;
    if (result.late_meeting[i] && m.circle_after) {
      // A late vehicle meets the formation on its circle slot instead: the
      // others have left the ring for the circle by then and turn through
      // every angle of it, so a point held on the ring would be in their way.
      // Its one phase is the TBG onto that slot, ending at the earliest time
      // the transition from rest stays within accel_max_mps2.
      const OrbitSpec c = circle_slot(m, at.target_w, out.circle_radius_m, slot_angle[assignment[i]]);
      const double t_on = earliest_onto(c, starts[i], at.t_now_s, t_meet, m.accel_max_mps2, at.step_s);
      vp.contact_w = sample(c, t_on).p_w;
      vp.phases.push_back(Phase{at.t_now_s, t_on, c});
      continue;
    }
    vp.phases.push_back(Phase{at.t_now_s, t_meet, hold_at(vp.contact_w)});
    if (m.circle_after) {
      // Second TBG phase: from the contact point onto the circle slot radially
      // outside it. Slots keep their angular spacing on the circle, so for two
      // vehicles they stay in opposite phase and never meet.
      const OrbitSpec c = circle_slot(m, at.target_w, out.circle_radius_m, slot_angle[assignment[i]]);
      vp.phases.push_back(Phase{t_meet, t_meet + m.circle_capture_s, c});
    }
  }
  return result;
}

PlanResult plan_catch(const CatchMission& m, const std::vector<Eigen::Vector3d>& starts) {
  CatchReplan at;
  at.t_now_s = m.t0_s;
  at.target_w = m.target_w;
  at.positions_w = starts;
  at.move_infeasible = false;
  for (std::size_t i = 0; i < starts.size(); ++i) at.ids.push_back(static_cast<std::uint32_t>(i));
  return replan_catch(m, at).plans;
}

PlanResult plan_catch(const CatchMission& m, const std::vector<Eigen::Vector3d>& starts,
                      const std::vector<std::uint32_t>& joining_later) {
  std::vector<char> waits(starts.size(), 0);
  for (std::uint32_t id : joining_later) {
    if (id >= starts.size()) throw std::invalid_argument("catch mission: joining vehicle " + std::to_string(id) + " does not exist");
    waits[id] = 1;
  }
  CatchReplan at;
  at.t_now_s = m.t0_s;
  at.target_w = m.target_w;
  at.move_infeasible = false;
  for (std::size_t i = 0; i < starts.size(); ++i)
    if (!waits[i]) {
      at.ids.push_back(static_cast<std::uint32_t>(i));
      at.positions_w.push_back(starts[i]);
    }
  if (at.ids.empty()) throw std::invalid_argument("catch mission: every vehicle joins later; at least one must fly from t0");
  PlanResult team = replan_catch(m, at).plans;
  PlanResult out = team;
  out.vehicles.clear();
  out.vehicles.resize(starts.size());
  for (VehiclePlan& vp : team.vehicles) out.vehicles[vp.vehicle_id] = std::move(vp);
  for (std::size_t i = 0; i < starts.size(); ++i)
    if (waits[i]) out.vehicles[i] = standby_plan(m, static_cast<std::uint32_t>(i), starts[i]);
  return out;
}

VehiclePlan standby_plan(const CatchMission& m, std::uint32_t id, const Eigen::Vector3d& start_w) {
  VehiclePlan vp;
  vp.vehicle_id = id;
  vp.contact_w = start_w;
  vp.yaw_ref_rad = m.yaw_ref_rad;
  vp.phases.push_back(Phase{m.t0_s, m.t_b_s, hold_at(start_w)});
  return vp;
}

PlanResult plan_track(const TrackMission& m, std::size_t n) {
  if (n == 0) throw std::invalid_argument("track mission: no vehicles");
  if (!(m.t_b_s > m.t0_s)) throw std::invalid_argument("track mission: t_b must be after t0");
  PlanResult out;
  out.vehicles.resize(n);
  out.planned_min_separation_m = n < 2 ? std::numeric_limits<double>::infinity() : m.formation_offset_w.norm();
  for (std::size_t i = 0; i < n; ++i) {
    VehiclePlan& vp = out.vehicles[i];
    vp.vehicle_id = static_cast<std::uint32_t>(i);
    OrbitSpec o = m.orbit;
    o.center_w += static_cast<double>(i) * m.formation_offset_w;
    vp.contact_w = sample(o, m.t_b_s).p_w;
    vp.yaw_ref_rad = m.yaw_ref_rad;
    vp.phases.push_back(Phase{m.t0_s, m.t_b_s, o});
  }
  return out;
}

}  // namespace kairos::plan
