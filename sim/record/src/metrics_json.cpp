#include "kairos/record/metrics_json.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace kairos::record {

namespace {
// JSON has no infinity: unmeasured figures are written as null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void put_age(nlohmann::json& o, const CommandAge& a) {
  o["command_age_p50_steps"] = a.p50_steps;
  o["command_age_p99_steps"] = a.p99_steps;
  o["command_age_max_steps"] = a.max_steps;
}

void put_transport(nlohmann::json& j, const TransportMetrics& t) {
  j["time_to_start_s"] = t.time_to_start_s;
  j["command_rtt_p50_us"] = t.command_rtt_p50_us;
  j["command_rtt_p99_us"] = t.command_rtt_p99_us;
  j["command_rtt_max_us"] = t.command_rtt_max_us;
  if (!t.realtime) return;
  const TransportMetrics::Realtime& r = *t.realtime;
  j["rate"] = r.rate;
  j["realtime_overruns"] = r.overruns;
  j["realtime_slip_s"] = r.slip_s;
  put_age(j, r.age);
  nlohmann::json h = nlohmann::json::object();  // age [steps] -> count
  for (const auto& [age, count] : r.age_histogram) h[std::to_string(age)] = count;
  j["command_age_histogram"] = h;
}
}  // namespace

const char* to_string(ExitReason r) {
  switch (r) {
    case ExitReason::kCompleted: return "completed";
    case ExitReason::kInterrupted: return "interrupted";
  }
  return "completed";
}

void write_metrics_json(const std::string& path, const RunInfo& info, const RunMetrics& m) {
  nlohmann::json j;
  j["scenario"] = info.scenario;
  j["seed"] = info.seed;
  j["agents"] = info.agents;
  j["mode"] = info.mode;
  j["dds"] = info.dds;
  j["sim_s"] = m.sim_s;
  j["steps"] = m.steps;
  j["wall_s"] = info.wall_s;
  j["realtime_factor"] = info.wall_s > 0 ? m.sim_s / info.wall_s : 0.0;
  j["t_b_s"] = info.t_b_s;
  j["min_separation_m"] = num(m.min_separation_m);
  j["min_separation_t_s"] = m.min_separation_t_s;
  j["safety_distance_m"] = info.safety_distance_m;
  j["ring_radius_m"] = info.ring_radius_m;
  j["planned_min_separation_m"] = num(info.planned_min_separation_m);
  j["plan_revisions"] = m.plan_revisions;
  if (m.target_moving) j["target_estimate_error_m"] = num(m.target_estimate_error_m);
  j["success"] = info.success;
  j["failure"] = info.failure;
  j["exit_reason"] = to_string(info.exit_reason);
  nlohmann::json vs = nlohmann::json::array();
  for (const VehicleMetrics& v : m.vehicles) {
    nlohmann::json o;
    o["id"] = v.id;
    o["initial_error_m"] = v.initial_error_m;
    o["arrival_error_m"] = num(v.arrival_error_m);
    o["arrival_ratio"] = v.initial_error_m > 0 ? num(v.arrival_error_m / v.initial_error_m) : nlohmann::json(nullptr);
    o["arrival_attitude_error_deg"] = num(v.arrival_attitude_error_deg);
    if (m.target_moving) o["arrival_error_true_m"] = num(v.arrival_error_true_m);
    o["plan_revisions"] = v.plan_revisions;
    o["replan_latency_max_s"] = v.replan_latency_max_s;
    o["removed"] = v.removed;
    o["joined_at_s"] = v.joined_at_s >= 0 ? nlohmann::json(v.joined_at_s) : nlohmann::json(nullptr);
    o["late"] = v.late;
    o["meeting_t_s"] = v.meeting_t_s;
    o["rms_error_after_tb_m"] = v.rms_error_after_tb_m;
    o["max_error_after_tb_m"] = v.max_error_after_tb_m;
    o["thrust_min_n"] = num(v.thrust_min_n);
    o["thrust_max_n"] = num(v.thrust_max_n);
    o["max_tilt_deg"] = v.max_tilt_deg;
    o["full_flips"] = v.full_flips;
    o["takeoff_drop_m"] = v.takeoff_drop_m;
    o["diverged"] = v.diverged;
    o["late_commands"] = v.late_commands;
    o["missing_commands"] = v.missing_commands;
    o["rejected_commands"] = v.rejected_commands;
    o["foreign_commands"] = v.foreign_commands;
    o["states_published"] = v.states_published;
    o["lost"] = v.lost;
    o["lost_reason"] = v.lost_reason;
    o["lost_at_s"] = v.lost ? nlohmann::json(v.lost_at_s) : nlohmann::json(nullptr);
    if (m.transport && m.transport->realtime && v.id < m.transport->realtime->vehicle_age.size())
      put_age(o, m.transport->realtime->vehicle_age[v.id]);
    vs.push_back(o);
  }
  j["vehicles"] = vs;
  if (m.transport) put_transport(j, *m.transport);
  if (info.shard)
    j["shard"] = {{"index", info.shard->index},
                  {"count", info.shard->count},
                  {"positions", info.shard->positions},
                  {"dt_s", info.shard->dt_s},
                  {"separation_criterion_m", info.shard->safety_distance_m},
                  {"failure_vehicle", info.shard->failure_vehicle >= 0 ? nlohmann::json(info.shard->failure_vehicle) : nlohmann::json(nullptr)}};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + path + " (check that the run directory is writable)");
    f << j.dump(2) << '\n';
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot move " + tmp + " to " + path);
}

}  // namespace kairos::record
