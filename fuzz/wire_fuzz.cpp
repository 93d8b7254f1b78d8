// Fuzz target: every wire conversion (wire/), fed arbitrary bytes as the msg
// struct (non-finite and huge doubles, n_phases above kMaxPhases, SwarmState
// count above kChunk, an AgentStatus note without its NUL). The properties
// are the wire's own contract:
//  * msg -> core / plan -> msg is the identity, bit for bit (NaN payloads
//    and signed zeros included), for every field the core type carries;
//  * WireError is the only error, thrown exactly when a count is above its
//    array (n_phases > kMaxPhases, count > kChunk, a plan of > kMaxPhases);
//  * a TargetFix is refused (WireError) exactly when its position is not
//    finite;
//  * AgentStatus::note_str never reads past the note (an unterminated one
//    gives its 64 chars); set_note keeps at most 63 and the NUL.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "kairos/wire/wire.hpp"

namespace {
using namespace kairos;
namespace msg = kairos::dds::msg;
constexpr const char* kTarget = "fuzz_wire";

template <class T>
bool same(const T& a, const T& b) {
  static_assert(std::is_trivially_copyable<T>::value && !std::is_class<T>::value, "scalars only");
  return std::memcmp(&a, &b, sizeof a) == 0;
}
template <class T, std::size_t N>
bool same(const std::array<T, N>& a, const std::array<T, N>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(T) * N) == 0;
}
void expect(bool ok, const char* what) {
  if (!ok) fuzz::fail(kTarget, what);
}

bool same_vehicle_state(const msg::VehicleState& a, const msg::VehicleState& b) {
  return same(a.id, b.id) && same(a.step, b.step) && same(a.t_s, b.t_s) && same(a.p_w, b.p_w) && same(a.v_w, b.v_w) &&
         same(a.q_wb, b.q_wb) && same(a.omega_b, b.omega_b) && same(a.stamp_ns, b.stamp_ns);
}
bool same_phase(const msg::Phase& a, const msg::Phase& b) {
  return same(a.t_start_s, b.t_start_s) && same(a.t_tbg_end_s, b.t_tbg_end_s) && same(a.center_w, b.center_w) &&
         same(a.axis_a_w, b.axis_a_w) && same(a.axis_b_w, b.axis_b_w) && same(a.radius_m, b.radius_m) &&
         same(a.radius_rate_mps, b.radius_rate_mps) && same(a.rate_radps, b.rate_radps) &&
         same(a.phase0_rad, b.phase0_rad) && same(a.climb_mps, b.climb_mps) && same(a.t_ref_s, b.t_ref_s) &&
         same(a.turns, b.turns) && same(a.ramp_s, b.ramp_s);
}
bool same_swarm_vehicle(const msg::SwarmVehicle& a, const msg::SwarmVehicle& b) {
  return same(a.id, b.id) && same(a.alive, b.alive) && same(a.p_w, b.p_w) && same(a.v_w, b.v_w) &&
         same(a.q_wb, b.q_wb) && same(a.omega_b, b.omega_b);
}
bool same_plan(const plan::VehiclePlan& a, const plan::VehiclePlan& b) {
  if (a.phases.size() != b.phases.size() || a.vehicle_id != b.vehicle_id || a.plan_id != b.plan_id ||
      std::memcmp(a.contact_w.data(), b.contact_w.data(), sizeof(double) * 3) != 0 || !same(a.yaw_ref_rad, b.yaw_ref_rad))
    return false;
  for (std::size_t i = 0; i < a.phases.size(); ++i)
    if (!same_phase(wire::to_msg(a.phases[i]), wire::to_msg(b.phases[i]))) return false;
  return true;
}

void vehicle_state(fuzz::Input& in) {
  const auto m = in.raw<msg::VehicleState>();
  expect(same_vehicle_state(wire::to_msg(m.id, m.step, m.t_s, wire::from_msg(m), m.stamp_ns), m),
         "VehicleState msg -> core -> msg changed a bit");
}

void command(fuzz::Input& in) {
  const auto m = in.raw<msg::Command>();
  const msg::Command b = wire::to_msg(m.id, m.step, wire::from_msg(m), m.state_stamp_ns, m.stamp_ns);
  expect(same(b.id, m.id) && same(b.step, m.step) && same(b.thrust_n, m.thrust_n) && same(b.torque_b, m.torque_b) &&
             same(b.state_stamp_ns, m.state_stamp_ns) && same(b.stamp_ns, m.stamp_ns),
         "Command msg -> core -> msg changed a bit");
}

void phase(fuzz::Input& in) {
  const auto m = in.raw<msg::Phase>();
  expect(same_phase(wire::to_msg(wire::from_msg(m)), m), "Phase msg -> plan -> msg changed a bit");
}

void plan_from_msg(fuzz::Input& in) {
  const auto m = in.raw<msg::Plan>();
  plan::VehiclePlan p;
  try {
    p = wire::from_msg(m);
  } catch (const wire::WireError&) {
    expect(m.n_phases > msg::Plan::kMaxPhases, "WireError for a plan with n_phases <= kMaxPhases");
    return;
  }
  expect(m.n_phases <= msg::Plan::kMaxPhases, "a plan with n_phases > kMaxPhases accepted");
  expect(p.phases.size() == m.n_phases, "plan phase count differs from n_phases");
  const msg::Plan b = wire::to_msg(p, wire::header_of(m));
  expect(same(b.vehicle_id, m.vehicle_id) && same(b.plan_id, m.plan_id) && same(b.n_vehicles, m.n_vehicles) &&
             same(b.target_w, m.target_w) && same(b.contact_w, m.contact_w) && same(b.yaw_ref_rad, m.yaw_ref_rad) &&
             same(b.n_phases, m.n_phases),
         "Plan msg -> plan -> msg changed a header bit");
  for (std::size_t i = 0; i < m.n_phases; ++i) expect(same_phase(b.phases[i], m.phases[i]), "Plan phase changed a bit");
  expect(same(b.t_b_s, m.n_phases ? m.phases[0].t_tbg_end_s : 0.0), "t_b_s is not the first TBG end");
  expect(same_plan(wire::from_msg(b), p), "plan -> msg -> plan changed a bit");
}

void plan_to_msg(fuzz::Input& in) {
  plan::VehiclePlan p;
  p.vehicle_id = in.raw<std::uint32_t>();
  p.contact_w = {in.real(), in.real(), in.real()};
  p.yaw_ref_rad = in.real();
  const std::size_t n = in.byte() % (2 * msg::Plan::kMaxPhases + 1);
  for (std::size_t i = 0; i < n; ++i) p.phases.push_back(wire::from_msg(in.raw<msg::Phase>()));
  p.plan_id = in.raw<std::uint32_t>();
  wire::PlanHeader h;
  h.n_vehicles = in.raw<std::uint32_t>();
  h.target_w = {in.real(), in.real(), in.real()};
  msg::Plan m;
  try {
    m = wire::to_msg(p, h);
  } catch (const wire::WireError&) {
    expect(n > msg::Plan::kMaxPhases, "WireError for a plan that fits");
    return;
  }
  expect(n <= msg::Plan::kMaxPhases, "a plan of more than kMaxPhases phases put on the wire");
  expect(same_plan(wire::from_msg(m), p), "plan -> msg -> plan changed a bit");
  const wire::PlanHeader hb = wire::header_of(m);
  expect(hb.n_vehicles == h.n_vehicles &&
             std::memcmp(hb.target_w.data(), h.target_w.data(), sizeof(double) * 3) == 0,
         "plan header changed");
}

void swarm_vehicle(fuzz::Input& in) {
  const auto v = in.raw<msg::SwarmVehicle>();
  msg::SwarmVehicle expected = v;
  expected.alive = v.alive != 0;
  expect(same_swarm_vehicle(wire::to_swarm_vehicle(v.id, v.alive != 0, wire::from_swarm_vehicle(v)), expected),
         "SwarmVehicle msg -> core -> msg changed a bit");
}

void swarm_state(fuzz::Input& in) {
  const auto s = in.raw<msg::SwarmState>();
  std::size_t count = 0;
  try {
    count = wire::swarm_count(s);
  } catch (const wire::WireError&) {
    expect(s.count > msg::SwarmState::kChunk, "WireError for a chunk that fits");
    return;
  }
  expect(count == s.count && count <= msg::SwarmState::kChunk, "swarm_count passed a count above kChunk");
  std::vector<core::VehicleState> xs;
  for (std::size_t j = 0; j < count; ++j) xs.push_back(wire::from_swarm_vehicle(s.vehicles[j]));
  // Re-chunk what was received as chunk 0 of a swarm of `count`: same vehicles, ids renumbered.
  const msg::SwarmState b = wire::to_swarm_chunk(0, s.step, s.t_s, xs);
  expect(b.count == count && b.n_total == count, "to_swarm_chunk count");
  for (std::size_t j = 0; j < count; ++j) {
    msg::SwarmVehicle e = s.vehicles[j];
    e.id = static_cast<std::uint32_t>(j);
    e.alive = 1;
    expect(same_swarm_vehicle(b.vehicles[j], e), "swarm chunk round trip changed a bit");
  }
}

void swarm_chunks(fuzz::Input& in) {
  const std::size_t n = in.raw<std::uint16_t>() % 200;
  const std::uint32_t chunk = in.raw<std::uint32_t>() % 16;
  std::vector<core::VehicleState> xs(n);
  std::vector<char> alive(in.flag() ? 0 : n);
  for (std::size_t i = 0; i < n; ++i) {
    xs[i] = wire::from_swarm_vehicle(in.raw<msg::SwarmVehicle>());
    if (!alive.empty()) alive[i] = static_cast<char>(in.byte() & 1);
  }
  const msg::SwarmState s = wire::to_swarm_chunk(chunk, 0, 0.0, xs, alive);
  const std::size_t first = std::size_t{chunk} * msg::SwarmState::kChunk;
  const std::size_t expected = first >= n ? 0 : std::min<std::size_t>(n - first, msg::SwarmState::kChunk);
  expect(wire::swarm_count(s) == expected, "chunk holds the wrong number of vehicles");
  expect(wire::swarm_chunks(n) >= 1 && (wire::swarm_chunks(n) - 1) * msg::SwarmState::kChunk <= (n ? n - 1 : 0),
         "swarm_chunks is not ceil(n / 32)");
  for (std::size_t j = 0; j < expected; ++j) {
    expect(s.vehicles[j].id == first + j, "chunk vehicle id");
    expect(s.vehicles[j].alive == (alive.empty() || alive[first + j] ? 1 : 0), "chunk vehicle alive flag");
  }
}

void target_fix(fuzz::Input& in) {
  const auto m = in.raw<msg::TargetFix>();
  const bool finite = std::isfinite(m.p_w[0]) && std::isfinite(m.p_w[1]) && std::isfinite(m.p_w[2]);
  Eigen::Vector3d p;
  try {
    p = wire::fix_position(m);
  } catch (const wire::WireError&) {
    expect(!finite, "WireError for a finite target fix");
    return;
  }
  expect(finite, "a non-finite target fix accepted");
  const msg::TargetFix b = wire::to_msg(m.target, m.step, m.t_s, p, m.stamp_ns);
  expect(same(b.target, m.target) && same(b.step, m.step) && same(b.t_s, m.t_s) && same(b.p_w, m.p_w) &&
             same(b.stamp_ns, m.stamp_ns),
         "TargetFix msg -> position -> msg changed a bit");
}

void agent_status(fuzz::Input& in) {
  auto st = in.raw<msg::AgentStatus>();
  // A received note need not hold its NUL (the IDL asks for it, a peer may not
  // send it): note_str stops at the array's end, all 64 chars.
  const std::string note = st.note_str();
  expect(note.size() <= msg::AgentStatus::kNoteLen, "note_str longer than the note");
  msg::AgentStatus b;
  b.set_note(note);
  expect(b.note_str() == note.substr(0, msg::AgentStatus::kNoteLen - 1), "set_note(note_str()) changed the note");
  const std::string text = in.rest();
  st.set_note(text);
  expect(st.note[msg::AgentStatus::kNoteLen - 1] == '\0', "set_note left the note unterminated");
  const std::string back = st.note_str();
  expect(back.size() <= msg::AgentStatus::kNoteLen - 1 && text.compare(0, back.size(), back) == 0,
         "set_note did not keep a prefix of the text");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  switch (in.byte() % 10) {
    case 0: vehicle_state(in); break;
    case 1: command(in); break;
    case 2: phase(in); break;
    case 3: plan_from_msg(in); break;
    case 4: plan_to_msg(in); break;
    case 5: swarm_vehicle(in); break;
    case 6: swarm_state(in); break;
    case 7: swarm_chunks(in); break;
    case 9: target_fix(in); break;
    default: agent_status(in); break;
  }
  return 0;
}
