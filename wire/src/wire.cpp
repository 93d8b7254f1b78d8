#include "kairos/wire/wire.hpp"

#include <algorithm>
#include <string>
#include <utility>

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

// Every conversion below visits the message with a designated visitor: one
// handler per IDL field (or an explicit Ignore), so a field added to the IDL
// does not compile here until it is converted or knowingly ignored.
template <auto Member> using F = msg::Field<Member>;
using msg::Designated;
using msg::Ignore;
using VS = msg::VehicleState;
using CM = msg::Command;
using PP = msg::PlanPhase;
using PL = msg::Plan;
using SV = msg::SwarmVehicle;
using SS = msg::SwarmState;
using TF = msg::TargetFix;

msg::VehicleState to_msg(std::uint32_t id, std::uint64_t step, double t_s, const core::VehicleState& x,
                         std::int64_t stamp_ns) {
  msg::VehicleState m;
  msg::for_each_field(m, Designated{
                             [&](F<&VS::id>, auto& v) { v = id; },
                             [&](F<&VS::step>, auto& v) { v = step; },
                             [&](F<&VS::t_s>, auto& v) { v = t_s; },
                             [&](F<&VS::p_w>, auto& v) { put3(v, x.p_w); },
                             [&](F<&VS::v_w>, auto& v) { put3(v, x.v_w); },
                             [&](F<&VS::q_wb>, auto& v) { put_q(v, x.q_wb); },
                             [&](F<&VS::omega_b>, auto& v) { put3(v, x.omega_b); },
                             [&](F<&VS::stamp_ns>, auto& v) { v = stamp_ns; },
                             [&](F<&VS::plan_id>, auto& v) { v = 0; },  // the sim's lockstep gate sets it
                         });
  return m;
}

core::VehicleState from_msg(const msg::VehicleState& m) {
  core::VehicleState x;
  msg::for_each_field(m, Designated{
                             // Addressing and timing: the node's business, not the core state.
                             Ignore<&VS::id, &VS::step, &VS::t_s, &VS::stamp_ns, &VS::plan_id>{},
                             [&](F<&VS::p_w>, const auto& v) { x.p_w = get3(v); },
                             [&](F<&VS::v_w>, const auto& v) { x.v_w = get3(v); },
                             [&](F<&VS::q_wb>, const auto& v) { x.q_wb = get_q(v); },
                             [&](F<&VS::omega_b>, const auto& v) { x.omega_b = get3(v); },
                         });
  return x;
}

msg::Command to_msg(std::uint32_t id, std::uint64_t step, const core::Command& c, std::int64_t state_stamp_ns,
                    std::int64_t stamp_ns) {
  msg::Command m;
  msg::for_each_field(m, Designated{
                             [&](F<&CM::id>, auto& v) { v = id; },
                             [&](F<&CM::step>, auto& v) { v = step; },
                             [&](F<&CM::thrust_n>, auto& v) { v = c.thrust_n; },
                             [&](F<&CM::torque_b>, auto& v) { put3(v, c.torque_b); },
                             [&](F<&CM::state_stamp_ns>, auto& v) { v = state_stamp_ns; },
                             [&](F<&CM::stamp_ns>, auto& v) { v = stamp_ns; },
                         });
  return m;
}

core::Command from_msg(const msg::Command& m) {
  core::Command c;
  msg::for_each_field(m, Designated{
                             Ignore<&CM::id, &CM::step, &CM::state_stamp_ns, &CM::stamp_ns>{},
                             [&](F<&CM::thrust_n>, const auto& v) { c.thrust_n = v; },
                             [&](F<&CM::torque_b>, const auto& v) { c.torque_b = get3(v); },
                         });
  return c;
}

msg::Phase to_msg(const plan::Phase& ph) {
  msg::Phase m;
  const plan::OrbitSpec& o = ph.orbit;
  msg::for_each_field(m, Designated{
                             [&](F<&PP::t_start_s>, auto& v) { v = ph.t_start_s; },
                             [&](F<&PP::t_tbg_end_s>, auto& v) { v = ph.t_tbg_end_s; },
                             [&](F<&PP::center_w>, auto& v) { put3(v, o.center_w); },
                             [&](F<&PP::axis_a_w>, auto& v) { put3(v, o.axis_a_w); },
                             [&](F<&PP::axis_b_w>, auto& v) { put3(v, o.axis_b_w); },
                             [&](F<&PP::radius_m>, auto& v) { v = o.radius_m; },
                             [&](F<&PP::radius_rate_mps>, auto& v) { v = o.radius_rate_mps; },
                             [&](F<&PP::rate_radps>, auto& v) { v = o.rate_radps; },
                             [&](F<&PP::phase0_rad>, auto& v) { v = o.phase0_rad; },
                             [&](F<&PP::climb_mps>, auto& v) { v = o.climb_mps; },
                             [&](F<&PP::t_ref_s>, auto& v) { v = o.t_ref_s; },
                             [&](F<&PP::turns>, auto& v) { v = o.turns; },
                             [&](F<&PP::ramp_s>, auto& v) { v = o.ramp_s; },
                         });
  return m;
}

plan::Phase from_msg(const msg::Phase& m) {
  plan::Phase ph;
  plan::OrbitSpec& o = ph.orbit;
  msg::for_each_field(m, Designated{
                             [&](F<&PP::t_start_s>, const auto& v) { ph.t_start_s = v; },
                             [&](F<&PP::t_tbg_end_s>, const auto& v) { ph.t_tbg_end_s = v; },
                             [&](F<&PP::center_w>, const auto& v) { o.center_w = get3(v); },
                             [&](F<&PP::axis_a_w>, const auto& v) { o.axis_a_w = get3(v); },
                             [&](F<&PP::axis_b_w>, const auto& v) { o.axis_b_w = get3(v); },
                             [&](F<&PP::radius_m>, const auto& v) { o.radius_m = v; },
                             [&](F<&PP::radius_rate_mps>, const auto& v) { o.radius_rate_mps = v; },
                             [&](F<&PP::rate_radps>, const auto& v) { o.rate_radps = v; },
                             [&](F<&PP::phase0_rad>, const auto& v) { o.phase0_rad = v; },
                             [&](F<&PP::climb_mps>, const auto& v) { o.climb_mps = v; },
                             [&](F<&PP::t_ref_s>, const auto& v) { o.t_ref_s = v; },
                             [&](F<&PP::turns>, const auto& v) { o.turns = v; },
                             [&](F<&PP::ramp_s>, const auto& v) { o.ramp_s = v; },
                         });
  return ph;
}

msg::Plan to_msg(const plan::VehiclePlan& p, const PlanHeader& h) {
  if (p.phases.size() > msg::Plan::kMaxPhases)
    throw WireError("plan of vehicle " + std::to_string(p.vehicle_id) + " has " + std::to_string(p.phases.size()) +
                    " phases; the wire carries at most " + std::to_string(msg::Plan::kMaxPhases));
  msg::Plan m;
  msg::for_each_field(m, Designated{
                             [&](F<&PL::vehicle_id>, auto& v) { v = p.vehicle_id; },
                             [&](F<&PL::plan_id>, auto& v) { v = p.plan_id; },
                             [&](F<&PL::n_vehicles>, auto& v) { v = h.n_vehicles; },
                             [&](F<&PL::target_w>, auto& v) { put3(v, h.target_w); },
                             [&](F<&PL::t_b_s>, auto& v) { v = p.phases.empty() ? 0.0 : p.phases.front().t_tbg_end_s; },
                             [&](F<&PL::contact_w>, auto& v) { put3(v, p.contact_w); },
                             [&](F<&PL::yaw_ref_rad>, auto& v) { v = p.yaw_ref_rad; },
                             [&](F<&PL::n_phases>, auto& v) { v = static_cast<std::uint8_t>(p.phases.size()); },
                             [&](F<&PL::phases>, auto& v) {
                               for (std::size_t i = 0; i < p.phases.size(); ++i) v[i] = to_msg(p.phases[i]);
                             },
                         });
  return m;
}

namespace {

// Both halves of a Plan: the VehiclePlan and the header fields it does not
// carry. Reads at most kMaxPhases phases (from_msg rejects more first).
std::pair<plan::VehiclePlan, PlanHeader> unpack(const msg::Plan& m) {
  plan::VehiclePlan p;
  PlanHeader h;
  msg::for_each_field(m, Designated{
                             [&](F<&PL::vehicle_id>, const auto& v) { p.vehicle_id = v; },
                             [&](F<&PL::plan_id>, const auto& v) { p.plan_id = v; },
                             [&](F<&PL::n_vehicles>, const auto& v) { h.n_vehicles = v; },
                             [&](F<&PL::target_w>, const auto& v) { h.target_w = get3(v); },
                             // Derived on the sending side from phases[0].t_tbg_end_s.
                             Ignore<&PL::t_b_s>{},
                             [&](F<&PL::contact_w>, const auto& v) { p.contact_w = get3(v); },
                             [&](F<&PL::yaw_ref_rad>, const auto& v) { p.yaw_ref_rad = v; },
                             // The length of phases, read with it.
                             Ignore<&PL::n_phases>{},
                             [&](F<&PL::phases>, const auto& v) {
                               const std::size_t n = std::min<std::size_t>(m.n_phases, msg::Plan::kMaxPhases);
                               p.phases.reserve(n);
                               for (std::size_t i = 0; i < n; ++i) p.phases.push_back(from_msg(v[i]));
                             },
                         });
  return {std::move(p), h};
}

}  // namespace

plan::VehiclePlan from_msg(const msg::Plan& m) {
  if (m.n_phases > msg::Plan::kMaxPhases)
    throw WireError("plan of vehicle " + std::to_string(m.vehicle_id) + " claims " + std::to_string(m.n_phases) +
                    " phases; at most " + std::to_string(msg::Plan::kMaxPhases) + " are valid");
  return unpack(m).first;
}

PlanHeader header_of(const msg::Plan& m) { return unpack(m).second; }

msg::SwarmVehicle to_swarm_vehicle(std::uint32_t id, bool alive, const core::VehicleState& x) {
  msg::SwarmVehicle m;
  msg::for_each_field(m, Designated{
                             [&](F<&SV::id>, auto& v) { v = id; },
                             [&](F<&SV::alive>, auto& v) { v = alive ? 1 : 0; },
                             [&](F<&SV::p_w>, auto& v) { put3(v, x.p_w); },
                             [&](F<&SV::v_w>, auto& v) { put3(v, x.v_w); },
                             [&](F<&SV::q_wb>, auto& v) { put_q(v, x.q_wb); },
                             [&](F<&SV::omega_b>, auto& v) { put3(v, x.omega_b); },
                         });
  return m;
}

core::VehicleState from_swarm_vehicle(const msg::SwarmVehicle& m) {
  core::VehicleState x;
  msg::for_each_field(m, Designated{
                             // Read by the caller, who indexes and filters the swarm.
                             Ignore<&SV::id, &SV::alive>{},
                             [&](F<&SV::p_w>, const auto& v) { x.p_w = get3(v); },
                             [&](F<&SV::v_w>, const auto& v) { x.v_w = get3(v); },
                             [&](F<&SV::q_wb>, const auto& v) { x.q_wb = get_q(v); },
                             [&](F<&SV::omega_b>, const auto& v) { x.omega_b = get3(v); },
                         });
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
  const std::size_t first = static_cast<std::size_t>(chunk) * msg::SwarmState::kChunk;
  const std::size_t last = std::min(states.size(), first + msg::SwarmState::kChunk);
  msg::SwarmState m;
  msg::for_each_field(m, Designated{
                             [&](F<&SS::chunk>, auto& v) { v = chunk; },
                             [&](F<&SS::step>, auto& v) { v = step; },
                             [&](F<&SS::t_s>, auto& v) { v = t_s; },
                             [&](F<&SS::n_total>, auto& v) { v = static_cast<std::uint32_t>(states.size()); },
                             [&](F<&SS::count>, auto& v) { v = last > first ? static_cast<std::uint32_t>(last - first) : 0; },
                             [&](F<&SS::vehicles>, auto& v) {
                               for (std::size_t i = first; i < last; ++i)
                                 v[i - first] = to_swarm_vehicle(static_cast<std::uint32_t>(i),
                                                                 alive.empty() || alive[i] != 0, states[i]);
                             },
                         });
  return m;
}

msg::TargetFix to_msg(std::uint32_t target, std::uint64_t step, double t_s, const Eigen::Vector3d& fix_w,
                      std::int64_t stamp_ns) {
  msg::TargetFix m;
  msg::for_each_field(m, Designated{
                             [&](F<&TF::target>, auto& v) { v = target; },
                             [&](F<&TF::step>, auto& v) { v = step; },
                             [&](F<&TF::t_s>, auto& v) { v = t_s; },
                             [&](F<&TF::p_w>, auto& v) { put3(v, fix_w); },
                             [&](F<&TF::stamp_ns>, auto& v) { v = stamp_ns; },
                         });
  return m;
}

Eigen::Vector3d fix_position(const msg::TargetFix& m) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  msg::for_each_field(m, Designated{
                             // Addressing and timing: the planner's business (it orders fixes by step).
                             Ignore<&TF::target, &TF::step, &TF::t_s, &TF::stamp_ns>{},
                             [&](F<&TF::p_w>, const auto& v) { p = get3(v); },
                         });
  if (!p.allFinite())
    throw WireError("target fix of step " + std::to_string(m.step) + " has a non-finite position");
  return p;
}

}  // namespace kairos::wire
