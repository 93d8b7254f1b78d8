// One function per kairos message type, fields in IDL order.
#include "kairos/mcap/kairos_cdr.hpp"

#include "kairos/mcap/cdr.hpp"

namespace kairos::mcap {
namespace {

void put_phase(CdrWriter& w, const dds::msg::PlanPhase& p) {
  w.put(p.t_start_s);
  w.put(p.t_tbg_end_s);
  w.put(p.center_w);
  w.put(p.axis_a_w);
  w.put(p.axis_b_w);
  w.put(p.radius_m);
  w.put(p.radius_rate_mps);
  w.put(p.rate_radps);
  w.put(p.phase0_rad);
  w.put(p.climb_mps);
  w.put(p.t_ref_s);
  w.put(p.turns);
  w.put(p.ramp_s);
}

void put_swarm_vehicle(CdrWriter& w, const dds::msg::SwarmVehicle& v) {
  w.put(v.id);
  w.put(v.alive);
  w.put(v.p_w);
  w.put(v.v_w);
  w.put(v.q_wb);
  w.put(v.omega_b);
}

}  // namespace

void to_cdr(const dds::msg::VehicleState& m, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put(m.id);
  w.put(m.step);
  w.put(m.t_s);
  w.put(m.p_w);
  w.put(m.v_w);
  w.put(m.q_wb);
  w.put(m.omega_b);
  w.put(m.stamp_ns);
}

void to_cdr(const dds::msg::Command& m, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put(m.id);
  w.put(m.step);
  w.put(m.thrust_n);
  w.put(m.torque_b);
  w.put(m.state_stamp_ns);
  w.put(m.stamp_ns);
}

void to_cdr(const dds::msg::Plan& m, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put(m.vehicle_id);
  w.put(m.plan_id);
  w.put(m.n_vehicles);
  w.put(m.target_w);
  w.put(m.t_b_s);
  w.put(m.contact_w);
  w.put(m.yaw_ref_rad);
  w.put(m.n_phases);
  for (const auto& p : m.phases) put_phase(w, p);
}

void to_cdr(const dds::msg::SwarmState& m, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put(m.chunk);
  w.put(m.step);
  w.put(m.t_s);
  w.put(m.n_total);
  w.put(m.count);
  for (const auto& v : m.vehicles) put_swarm_vehicle(w, v);
}

void to_cdr(const dds::msg::AgentStatus& m, std::vector<std::uint8_t>& out) {
  CdrWriter w(out);
  w.put(m.id);
  w.put(m.phase);
  w.put(m.step);
  w.put(m.health_flags);
  w.put(m.note);
}

}  // namespace kairos::mcap
