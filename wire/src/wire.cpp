#include "kairos/wire/wire.hpp"

#include <algorithm>
#include <string>

namespace kairos::wire {

namespace {

inline void put3(std::array<double, 3>& out, const Eigen::Vector3d& v) {
  out[0] = v[0];
  out[1] = v[1];
  out[2] = v[2];
}
inline Eigen::Vector3d get3(const std::array<double, 3>& a) { return Eigen::Vector3d(a[0], a[1], a[2]); }
inline void put_q(std::array<double, 4>& out, const Eigen::Quaterniond& q) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}
// Eigen's (w, x, y, z) constructor stores the coefficients as given (no normalisation).
inline Eigen::Quaterniond get_q(const std::array<double, 4>& a) { return Eigen::Quaterniond(a[0], a[1], a[2], a[3]); }

}  // namespace

msg::VehicleState to_msg(std::uint32_t id, std::uint64_t step, double t_s, const core::VehicleState& x,
                         std::int64_t stamp_ns) {
  msg::VehicleState m;
  m.id = id;
  m.step = step;
  m.t_s = t_s;
  put3(m.p_w, x.p_w);
  put3(m.v_w, x.v_w);
  put_q(m.q_wb, x.q_wb);
  put3(m.omega_b, x.omega_b);
  m.stamp_ns = stamp_ns;
  return m;
}

core::VehicleState from_msg(const msg::VehicleState& m) {
  core::VehicleState x;
  x.p_w = get3(m.p_w);
  x.v_w = get3(m.v_w);
  x.q_wb = get_q(m.q_wb);
  x.omega_b = get3(m.omega_b);
  return x;
}

msg::Command to_msg(std::uint32_t id, std::uint64_t step, const core::Command& c, std::int64_t state_stamp_ns,
                    std::int64_t stamp_ns) {
  msg::Command m;
  m.id = id;
  m.step = step;
  m.thrust_n = c.thrust_n;
  put3(m.torque_b, c.torque_b);
  m.state_stamp_ns = state_stamp_ns;
  m.stamp_ns = stamp_ns;
  return m;
}

core::Command from_msg(const msg::Command& m) {
  core::Command c;
  c.thrust_n = m.thrust_n;
  c.torque_b = get3(m.torque_b);
  return c;
}

msg::Phase to_msg(const plan::Phase& ph) {
  msg::Phase m;
  m.t_start_s = ph.t_start_s;
  m.t_tbg_end_s = ph.t_tbg_end_s;
  const plan::OrbitSpec& o = ph.orbit;
  put3(m.center_w, o.center_w);
  put3(m.axis_a_w, o.axis_a_w);
  put3(m.axis_b_w, o.axis_b_w);
  m.radius_m = o.radius_m;
  m.radius_rate_mps = o.radius_rate_mps;
  m.rate_radps = o.rate_radps;
  m.phase0_rad = o.phase0_rad;
  m.climb_mps = o.climb_mps;
  m.t_ref_s = o.t_ref_s;
  m.turns = o.turns;
  m.ramp_s = o.ramp_s;
  return m;
}

plan::Phase from_msg(const msg::Phase& m) {
  plan::Phase ph;
  ph.t_start_s = m.t_start_s;
  ph.t_tbg_end_s = m.t_tbg_end_s;
  plan::OrbitSpec& o = ph.orbit;
  o.center_w = get3(m.center_w);
  o.axis_a_w = get3(m.axis_a_w);
  o.axis_b_w = get3(m.axis_b_w);
  o.radius_m = m.radius_m;
  o.radius_rate_mps = m.radius_rate_mps;
  o.rate_radps = m.rate_radps;
  o.phase0_rad = m.phase0_rad;
  o.climb_mps = m.climb_mps;
  o.t_ref_s = m.t_ref_s;
  o.turns = m.turns;
  o.ramp_s = m.ramp_s;
  return ph;
}

msg::Plan to_msg(const plan::VehiclePlan& p, const PlanHeader& h) {
  if (p.phases.size() > msg::Plan::kMaxPhases)
    throw WireError("plan of vehicle " + std::to_string(p.vehicle_id) + " has " + std::to_string(p.phases.size()) +
                    " phases; the wire carries at most " + std::to_string(msg::Plan::kMaxPhases));
  msg::Plan m;
  m.vehicle_id = p.vehicle_id;
  m.plan_id = h.plan_id;
  m.n_vehicles = h.n_vehicles;
  put3(m.target_w, h.target_w);
  m.t_b_s = p.phases.empty() ? 0.0 : p.phases.front().t_tbg_end_s;
  put3(m.contact_w, p.contact_w);
  m.yaw_ref_rad = p.yaw_ref_rad;
  m.n_phases = static_cast<std::uint8_t>(p.phases.size());
  for (std::size_t i = 0; i < p.phases.size(); ++i) m.phases[i] = to_msg(p.phases[i]);
  return m;
}

plan::VehiclePlan from_msg(const msg::Plan& m) {
  if (m.n_phases > msg::Plan::kMaxPhases)
    throw WireError("plan of vehicle " + std::to_string(m.vehicle_id) + " claims " + std::to_string(m.n_phases) +
                    " phases; at most " + std::to_string(msg::Plan::kMaxPhases) + " are valid");
  plan::VehiclePlan p;
  p.vehicle_id = m.vehicle_id;
  p.contact_w = get3(m.contact_w);
  p.yaw_ref_rad = m.yaw_ref_rad;
  p.phases.reserve(m.n_phases);
  for (std::size_t i = 0; i < m.n_phases; ++i) p.phases.push_back(from_msg(m.phases[i]));
  return p;
}

PlanHeader header_of(const msg::Plan& m) {
  PlanHeader h;
  h.plan_id = m.plan_id;
  h.n_vehicles = m.n_vehicles;
  h.target_w = get3(m.target_w);
  return h;
}

msg::SwarmVehicle to_swarm_vehicle(std::uint32_t id, bool alive, const core::VehicleState& x) {
  msg::SwarmVehicle v;
  v.id = id;
  v.alive = alive ? 1 : 0;
  put3(v.p_w, x.p_w);
  put3(v.v_w, x.v_w);
  put_q(v.q_wb, x.q_wb);
  put3(v.omega_b, x.omega_b);
  return v;
}

core::VehicleState from_swarm_vehicle(const msg::SwarmVehicle& v) {
  core::VehicleState x;
  x.p_w = get3(v.p_w);
  x.v_w = get3(v.v_w);
  x.q_wb = get_q(v.q_wb);
  x.omega_b = get3(v.omega_b);
  return x;
}

std::size_t swarm_count(const msg::SwarmState& s) {
  if (s.count > msg::SwarmState::kChunk)
    throw WireError("swarm chunk " + std::to_string(s.chunk) + " claims " + std::to_string(s.count) +
                    " vehicles; a chunk carries at most " + std::to_string(msg::SwarmState::kChunk));
  return s.count;
}

std::size_t swarm_chunks(std::size_t n) {
  return std::max<std::size_t>(1, (n + msg::SwarmState::kChunk - 1) / msg::SwarmState::kChunk);
}

msg::SwarmState to_swarm_chunk(std::uint32_t chunk, std::uint64_t step, double t_s,
                               const std::vector<core::VehicleState>& states, const std::vector<char>& alive) {
  msg::SwarmState s;
  s.chunk = chunk;
  s.step = step;
  s.t_s = t_s;
  s.n_total = static_cast<std::uint32_t>(states.size());
  const std::size_t first = static_cast<std::size_t>(chunk) * msg::SwarmState::kChunk;
  const std::size_t last = std::min(states.size(), first + msg::SwarmState::kChunk);
  s.count = last > first ? static_cast<std::uint32_t>(last - first) : 0;
  for (std::size_t i = first; i < last; ++i)
    s.vehicles[i - first] =
        to_swarm_vehicle(static_cast<std::uint32_t>(i), alive.empty() || alive[i] != 0, states[i]);
  return s;
}

}  // namespace kairos::wire
