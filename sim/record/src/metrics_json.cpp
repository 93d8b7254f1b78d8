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
}  // namespace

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
  j["success"] = info.success;
  j["failure"] = info.failure;
  j["exit_reason"] = info.exit_reason;
  nlohmann::json vs = nlohmann::json::array();
  for (const VehicleMetrics& v : m.vehicles) {
    nlohmann::json o;
    o["id"] = v.id;
    o["initial_error_m"] = v.initial_error_m;
    o["arrival_error_m"] = num(v.arrival_error_m);
    o["arrival_ratio"] = v.initial_error_m > 0 ? num(v.arrival_error_m / v.initial_error_m) : nlohmann::json(nullptr);
    o["arrival_attitude_error_deg"] = num(v.arrival_attitude_error_deg);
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
    o["lost"] = v.lost;
    o["lost_reason"] = v.lost_reason;
    o["lost_at_s"] = v.lost ? nlohmann::json(v.lost_at_s) : nlohmann::json(nullptr);
    vs.push_back(o);
  }
  j["vehicles"] = vs;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + path + " (check that the run directory is writable)");
    f << j.dump(2) << '\n';
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot move " + tmp + " to " + path);
}

}  // namespace kairos::record
