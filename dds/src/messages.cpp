#include "kairos/dds/messages.hpp"

namespace kairos::dds::msg {

bool operator==(const VehicleState& a, const VehicleState& b) {
  return a.id == b.id && a.step == b.step && a.t_s == b.t_s && a.p_w == b.p_w && a.v_w == b.v_w &&
         a.q_wb == b.q_wb && a.omega_b == b.omega_b && a.stamp_ns == b.stamp_ns;
}
bool operator==(const Command& a, const Command& b) {
  return a.id == b.id && a.step == b.step && a.thrust_n == b.thrust_n && a.torque_b == b.torque_b &&
         a.state_stamp_ns == b.state_stamp_ns && a.stamp_ns == b.stamp_ns;
}
bool operator==(const Phase& a, const Phase& b) {
  return a.t_start_s == b.t_start_s && a.t_tbg_end_s == b.t_tbg_end_s && a.center_w == b.center_w &&
         a.axis_a_w == b.axis_a_w && a.axis_b_w == b.axis_b_w && a.radius_m == b.radius_m &&
         a.radius_rate_mps == b.radius_rate_mps && a.rate_radps == b.rate_radps && a.phase0_rad == b.phase0_rad &&
         a.climb_mps == b.climb_mps && a.t_ref_s == b.t_ref_s && a.turns == b.turns && a.ramp_s == b.ramp_s;
}
bool operator==(const Plan& a, const Plan& b) {
  return a.vehicle_id == b.vehicle_id && a.plan_id == b.plan_id && a.n_vehicles == b.n_vehicles &&
         a.target_w == b.target_w && a.t_b_s == b.t_b_s && a.contact_w == b.contact_w &&
         a.yaw_ref_rad == b.yaw_ref_rad && a.n_phases == b.n_phases && a.phases == b.phases;
}
bool operator==(const SwarmVehicle& a, const SwarmVehicle& b) {
  return a.id == b.id && a.alive == b.alive && a.p_w == b.p_w && a.v_w == b.v_w && a.q_wb == b.q_wb &&
         a.omega_b == b.omega_b;
}
bool operator==(const SwarmState& a, const SwarmState& b) {
  return a.chunk == b.chunk && a.step == b.step && a.t_s == b.t_s && a.n_total == b.n_total &&
         a.count == b.count && a.vehicles == b.vehicles;
}
bool operator==(const AgentStatus& a, const AgentStatus& b) {
  return a.id == b.id && a.phase == b.phase && a.step == b.step && a.health_flags == b.health_flags &&
         a.note == b.note;
}

}  // namespace kairos::dds::msg
