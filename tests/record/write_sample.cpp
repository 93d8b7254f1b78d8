// kairos-mcap-sample OUT_DIR: writes a known sequence of every kairos message
// type to OUT_DIR/sample-{none,lz4,zstd}.mcap (small chunks, so many chunk
// boundaries) and the expected decoded values to OUT_DIR/expected.json
// (64-bit integers as decimal strings, so JavaScript compares them exactly).
// validate.mjs reads both with Foxglove's libraries.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kairos/mcap/kairos_cdr.hpp"

namespace msg = kairos::dds::msg;
using nlohmann::json;
using namespace kairos::mcap;

namespace {

json s64(std::int64_t v) { return std::to_string(v); }
json u64(std::uint64_t v) { return std::to_string(v); }

json to_json(const msg::VehicleState& m) {
  return {{"id", m.id}, {"step", u64(m.step)}, {"t_s", m.t_s}, {"p_w", m.p_w}, {"v_w", m.v_w},
          {"q_wb", m.q_wb}, {"omega_b", m.omega_b}, {"stamp_ns", s64(m.stamp_ns)}, {"plan_id", m.plan_id}};
}
json to_json(const msg::TargetFix& m) {
  return {{"target", m.target}, {"step", u64(m.step)}, {"t_s", m.t_s}, {"p_w", m.p_w}, {"stamp_ns", s64(m.stamp_ns)}};
}
json to_json(const msg::Command& m) {
  return {{"id", m.id}, {"step", u64(m.step)}, {"thrust_n", m.thrust_n}, {"torque_b", m.torque_b},
          {"state_stamp_ns", s64(m.state_stamp_ns)}, {"stamp_ns", s64(m.stamp_ns)}};
}
json to_json(const msg::PlanPhase& p) {
  return {{"t_start_s", p.t_start_s}, {"t_tbg_end_s", p.t_tbg_end_s}, {"center_w", p.center_w},
          {"axis_a_w", p.axis_a_w}, {"axis_b_w", p.axis_b_w}, {"radius_m", p.radius_m},
          {"radius_rate_mps", p.radius_rate_mps}, {"rate_radps", p.rate_radps}, {"phase0_rad", p.phase0_rad},
          {"climb_mps", p.climb_mps}, {"t_ref_s", p.t_ref_s}, {"turns", p.turns}, {"ramp_s", p.ramp_s}};
}
json to_json(const msg::Plan& m) {
  json phases = json::array();
  for (const auto& p : m.phases) phases.push_back(to_json(p));
  return {{"vehicle_id", m.vehicle_id}, {"plan_id", m.plan_id}, {"n_vehicles", m.n_vehicles},
          {"target_w", m.target_w}, {"t_b_s", m.t_b_s}, {"contact_w", m.contact_w},
          {"yaw_ref_rad", m.yaw_ref_rad}, {"n_phases", m.n_phases}, {"phases", phases}};
}
json to_json(const msg::SwarmState& m) {
  json vs = json::array();
  for (const auto& v : m.vehicles)
    vs.push_back({{"id", v.id}, {"alive", v.alive}, {"p_w", v.p_w}, {"v_w", v.v_w}, {"q_wb", v.q_wb},
                  {"omega_b", v.omega_b}});
  return {{"chunk", m.chunk}, {"step", u64(m.step)}, {"t_s", m.t_s}, {"n_total", m.n_total},
          {"count", m.count}, {"vehicles", vs}};
}
json to_json(const msg::AgentStatus& m) {
  // char note[64] compared as the whole 64-byte array of character codes.
  std::vector<int> note(m.note.begin(), m.note.end());
  return {{"id", m.id}, {"phase", m.phase}, {"step", u64(m.step)}, {"health_flags", m.health_flags},
          {"note", note}, {"plan_id", m.plan_id}, {"plan_switch_t_s", m.plan_switch_t_s},
          {"plan_switch_ns", s64(m.plan_switch_ns)}};
}

constexpr double kPi = 3.14159265358979323846;
constexpr int kVehicles = 3;
constexpr int kSteps = 400;
constexpr std::uint64_t kDtNs = 1'000'000;                  // 1 kHz
constexpr std::uint64_t kT0Ns = 1'765'000'000'000'000'000;  // log time epoch (> 2^53)

struct Sink {
  McapWriter& w;
  json& expected;
  std::vector<std::uint8_t> buf;
  template <class T>
  void emit(ChannelId c, const std::string& topic, std::uint32_t seq, std::uint64_t log, std::uint64_t pub,
            const T& m) {
    to_cdr(m, buf);
    w.write(c, seq, log, pub, buf);
    expected.push_back({{"topic", topic}, {"schema", std::string(kSchemaName<T>)}, {"sequence", seq},
                        {"log_time", u64(log)}, {"publish_time", u64(pub)}, {"value", to_json(m)}});
  }
};

void write_file(const std::string& path, Compression comp, json& expected) {
  McapWriter w(path, {comp, 8192, "", "kairos-mcap-sample"});
  Sink s{w, expected, {}};
  const SchemaId s_state = add_kairos_schema<msg::VehicleState>(w);
  const SchemaId s_cmd = add_kairos_schema<msg::Command>(w);
  const SchemaId s_plan = add_kairos_schema<msg::Plan>(w);
  const SchemaId s_swarm = add_kairos_schema<msg::SwarmState>(w);
  const SchemaId s_status = add_kairos_schema<msg::AgentStatus>(w);
  const SchemaId s_target = add_kairos_schema<msg::TargetFix>(w);
  std::vector<ChannelId> ch_state, ch_cmd;
  for (int i = 0; i < kVehicles; ++i) {
    ch_state.push_back(w.add_channel("kairos/vehicle/" + std::to_string(i) + "/state", kCdrEncoding, s_state));
    ch_cmd.push_back(w.add_channel("kairos/vehicle/" + std::to_string(i) + "/command", kCdrEncoding, s_cmd,
                                   {{"vehicle", std::to_string(i)}}));
  }
  const ChannelId ch_plan = w.add_channel("kairos/plan", kCdrEncoding, s_plan);
  const ChannelId ch_swarm = w.add_channel("kairos/swarm", kCdrEncoding, s_swarm);
  const ChannelId ch_status = w.add_channel("kairos/status", kCdrEncoding, s_status);
  const ChannelId ch_target = w.add_channel("kairos/target", kCdrEncoding, s_target);

  std::uint32_t plan_seq = 0, swarm_seq = 0, status_seq = 0, target_seq = 0;
  for (int i = 0; i < kVehicles; ++i) {
    msg::Plan p;
    p.vehicle_id = static_cast<std::uint32_t>(i);
    p.plan_id = 7;
    p.n_vehicles = kVehicles;
    p.target_w = {1.0 / 3.0 + i, -2.5 * i, 1.25};
    p.t_b_s = 4.0 + 0.1 * i;
    p.contact_w = {0.0, 0.0, 1.5};
    p.yaw_ref_rad = -kPi / (i + 1);
    p.n_phases = 2;
    for (std::size_t k = 0; k < p.phases.size(); ++k) {
      auto& ph = p.phases[k];
      const double x = static_cast<double>(k) + 0.01 * i;
      ph = {x, x + 0.5, {x, -x, 1e-300}, {1, 0, 0}, {0, 1, 0}, 0.7 + x, -1e-3, 2.0 * kPi, x / 7.0,
            0.05, x * 3.0, 2.0, 0.25};
    }
    s.emit(ch_plan, "kairos/plan", plan_seq++, kT0Ns, kT0Ns - 5, p);
  }
  for (int k = 0; k < kSteps; ++k) {
    const std::uint64_t log = kT0Ns + static_cast<std::uint64_t>(k) * kDtNs;
    for (int i = 0; i < kVehicles; ++i) {
      const double t = 0.001 * k;
      msg::VehicleState v;
      v.id = static_cast<std::uint32_t>(i);
      v.step = static_cast<std::uint64_t>(k) + (i == 2 ? (std::uint64_t{1} << 63) : 0);
      v.t_s = t;
      v.p_w = {std::sin(t + i), std::cos(t) * i, 1.0 + t / 3.0};
      v.v_w = {std::cos(t + i), -std::sin(t) * i, 1.0 / 3.0};
      const double a = 0.5 * t;
      v.q_wb = {std::cos(a), 0.0, 0.0, std::sin(a)};
      v.omega_b = {0.0, -0.0, 1.0};
      v.stamp_ns = (i == 1 ? -1 : 1) * (std::int64_t{1'700'000'000'000'000'000} + k * 1'000'003);
      v.plan_id = k < 200 ? 1u : 0xFFFFFFFFu;
      s.emit(ch_state[i], "kairos/vehicle/" + std::to_string(i) + "/state", static_cast<std::uint32_t>(k), log,
             static_cast<std::uint64_t>(k) * kDtNs, v);

      msg::Command c;
      c.id = v.id;
      c.step = static_cast<std::uint64_t>(k);
      c.thrust_n = 9.81 * (1.0 + 0.01 * std::sin(7.0 * t));
      c.torque_b = {1e-5 * k, -2e-5 * k, 3e-7};
      c.state_stamp_ns = v.stamp_ns;
      c.stamp_ns = v.stamp_ns + 12345;
      s.emit(ch_cmd[i], "kairos/vehicle/" + std::to_string(i) + "/command", static_cast<std::uint32_t>(k),
             log + 200'000, log + 150'000, c);
    }
    if (k % 50 == 0) {
      msg::SwarmState sw;
      sw.step = static_cast<std::uint64_t>(k);
      sw.t_s = 0.001 * k;
      sw.n_total = kVehicles;
      sw.count = kVehicles;
      for (int i = 0; i < kVehicles; ++i) {
        auto& sv = sw.vehicles[i];
        sv.id = static_cast<std::uint32_t>(i);
        sv.alive = 1;
        sv.p_w = {0.1 * i, 0.2 * k, 0.3};
        sv.v_w = {-0.1, 0.0, 0.1 * i};
        sv.q_wb = {1.0, 0.0, 0.0, 0.0};
        sv.omega_b = {0.0, 0.01 * k, 0.0};
      }
      s.emit(ch_swarm, "kairos/swarm", swarm_seq++, log + 300'000, log, sw);
      msg::TargetFix fix;
      fix.target = 0;
      fix.step = static_cast<std::uint64_t>(k);
      fix.t_s = 0.001 * k;
      fix.p_w = {0.2 * fix.t_s, -1e-300, 2.0};
      fix.stamp_ns = -static_cast<std::int64_t>(k) * 3;
      s.emit(ch_target, "kairos/target", target_seq++, log + 350'000, log, fix);
      for (int i = 0; i < kVehicles; ++i) {
        msg::AgentStatus st;
        st.id = static_cast<std::uint32_t>(i);
        st.phase = msg::AgentStatus::kFlying;
        st.step = static_cast<std::uint64_t>(k);
        st.health_flags = k == 100 ? 0x80000001u : 0u;
        st.set_note("flying step " + std::to_string(k) + " vehicle " + std::to_string(i));
        st.plan_id = k < 200 ? 1u : 2u;
        st.plan_switch_t_s = k < 200 ? -1.0 : 0.2 + 1e-3 * i;
        st.plan_switch_ns = k < 200 ? 0 : static_cast<std::int64_t>(kT0Ns + 200 * kDtNs);
        s.emit(ch_status, "kairos/status", status_seq++, log + 400'000, log + 399'000, st);
      }
    }
  }
  w.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: kairos-mcap-sample OUT_DIR\n";
    return 3;
  }
  const std::string dir = argv[1];
  try {
    json expected;
    for (const char* name : {"none", "lz4", "zstd"}) {
      json e = json::array();
      write_file(dir + "/sample-" + name + ".mcap", parse_compression(name), e);
      expected = std::move(e);  // identical sequence in every file
    }
    std::ofstream out(dir + "/expected.json");
    out << expected.dump() << '\n';
    if (!out) {
      std::cerr << "kairos-mcap-sample: cannot write " << dir << "/expected.json\n";
      return 2;
    }
  } catch (const McapError& e) {
    std::cerr << "kairos-mcap-sample: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
