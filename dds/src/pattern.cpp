// Deterministic per-(type, index) patterns: each field gets its own value so a
// swapped, truncated or mis-mapped field is caught.
#include "kairos/dds/pattern.hpp"

#include <cstdio>

namespace kairos::dds::pattern {
namespace {

// Field value generator: distinct, exactly representable doubles.
struct Gen {
  std::uint64_t index;
  std::uint64_t field = 0;
  double d() {
    ++field;
    return static_cast<double>(index % 1'000'000) * 1024.0 + static_cast<double>(field) * 0.5 + 0.0625;
  }
  template <std::size_t N> void arr(std::array<double, N>& a) {
    for (auto& x : a) x = d();
  }
  std::int64_t i64() { ++field; return static_cast<std::int64_t>(index) * 1'000'003LL + static_cast<std::int64_t>(field) - 500; }
  std::uint32_t u32() { ++field; return static_cast<std::uint32_t>((index * 131u + field * 7u) & 0xffffffffu); }
  std::uint8_t u8() { ++field; return static_cast<std::uint8_t>((index * 3u + field) & 0xffu); }
};

std::uint32_t key_of(std::uint64_t index, std::uint32_t n_keys) {
  return static_cast<std::uint32_t>(index % (n_keys == 0 ? 1u : n_keys));
}

void fill_phase(msg::Phase& p, Gen& g) {
  p.t_start_s = g.d();
  p.t_tbg_end_s = g.d();
  g.arr(p.center_w);
  g.arr(p.axis_a_w);
  g.arr(p.axis_b_w);
  p.radius_m = g.d();
  p.radius_rate_mps = g.d();
  p.rate_radps = g.d();
  p.phase0_rad = g.d();
  p.climb_mps = g.d();
  p.t_ref_s = g.d();
  p.turns = g.d();
  p.ramp_s = g.d();
}

template <class T> std::string check(const T& m, std::uint32_t n_keys, const char* what) {
  const auto expect = make<T>(index_of(m), n_keys);
  if (m == expect) return {};
  return std::string(what) + " #" + std::to_string(index_of(m)) + " differs from the pattern";
}

}  // namespace

void fill(msg::VehicleState& m, std::uint64_t index, std::uint32_t n_keys) {
  Gen g{index};
  m.id = key_of(index, n_keys);
  m.step = index;
  m.t_s = g.d();
  g.arr(m.p_w);
  g.arr(m.v_w);
  g.arr(m.q_wb);
  g.arr(m.omega_b);
  m.stamp_ns = g.i64();
}

void fill(msg::Command& m, std::uint64_t index, std::uint32_t n_keys) {
  Gen g{index};
  m.id = key_of(index, n_keys);
  m.step = index;
  m.thrust_n = g.d();
  g.arr(m.torque_b);
  m.state_stamp_ns = g.i64();
  m.stamp_ns = g.i64();
}

void fill(msg::Plan& m, std::uint64_t index, std::uint32_t n_keys) {
  Gen g{index};
  m.vehicle_id = key_of(index, n_keys);
  m.plan_id = static_cast<std::uint32_t>(index);
  m.n_vehicles = g.u32();
  g.arr(m.target_w);
  m.t_b_s = g.d();
  g.arr(m.contact_w);
  m.yaw_ref_rad = g.d();
  m.n_phases = static_cast<std::uint8_t>(1 + index % msg::Plan::kMaxPhases);
  for (auto& p : m.phases) fill_phase(p, g);
}

void fill(msg::SwarmState& m, std::uint64_t index, std::uint32_t n_keys) {
  Gen g{index};
  m.chunk = key_of(index, n_keys);
  m.step = index;
  m.t_s = g.d();
  m.n_total = g.u32();
  m.count = static_cast<std::uint32_t>(1 + index % msg::SwarmState::kChunk);
  for (auto& v : m.vehicles) {
    v.id = g.u32();
    v.alive = g.u8();
    g.arr(v.p_w);
    g.arr(v.v_w);
    g.arr(v.q_wb);
    g.arr(v.omega_b);
  }
}

void fill(msg::AgentStatus& m, std::uint64_t index, std::uint32_t n_keys) {
  Gen g{index};
  m.id = key_of(index, n_keys);
  m.step = index;
  m.phase = static_cast<std::uint8_t>(index % 5);
  m.health_flags = g.u32();
  m.note.fill('\0');
  char buf[msg::AgentStatus::kNoteLen];
  // Long enough to fill most of the array: catches truncation and offset bugs.
  std::snprintf(buf, sizeof buf, "status %llu: the quick brown fox jumps over the lazy dog!",
                static_cast<unsigned long long>(index));
  m.set_note(buf);
}

std::uint64_t index_of(const msg::VehicleState& m) { return m.step; }
std::uint64_t index_of(const msg::Command& m) { return m.step; }
std::uint64_t index_of(const msg::Plan& m) { return m.plan_id; }
std::uint64_t index_of(const msg::SwarmState& m) { return m.step; }
std::uint64_t index_of(const msg::AgentStatus& m) { return m.step; }

std::string mismatch(const msg::VehicleState& m, std::uint32_t k) { return check(m, k, "VehicleState"); }
std::string mismatch(const msg::Command& m, std::uint32_t k) { return check(m, k, "Command"); }
std::string mismatch(const msg::Plan& m, std::uint32_t k) { return check(m, k, "Plan"); }
std::string mismatch(const msg::SwarmState& m, std::uint32_t k) { return check(m, k, "SwarmState"); }
std::string mismatch(const msg::AgentStatus& m, std::uint32_t k) { return check(m, k, "AgentStatus"); }

}  // namespace kairos::dds::pattern
