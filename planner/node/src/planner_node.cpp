#include "planner_node.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "kairos/dds/topics.hpp"
#include "kairos/node/common.hpp"
#include "kairos/wire/wire.hpp"

namespace kairos::planner_node {

namespace msg = dds::msg;
using namespace std::chrono_literals;

namespace {

struct Arrival {
  bool seen = false;
  std::uint64_t step = 0;  // step of the sample used
  double error_m = std::numeric_limits<double>::infinity();
  bool alive = true;
};

void write_json(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + path + " (check that the run directory is writable)");
    f << j.dump(2) << '\n';
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot move " + tmp + " to " + path);
}

}  // namespace

int run(const PlannerOptions& o, const std::atomic<bool>& stop) {
  const scenario::Core& s = o.scenario;
  const std::size_t n = o.agents;
  const std::size_t chunks = wire::swarm_chunks(n);
  const std::uint64_t steps = scenario::last_step(s);

  dds::ParticipantOptions po;
  po.name = "kairos-planner";
  po.security = o.security;
  auto p = dds::make_participant(o.vendor, o.domain, po);
  auto swarm_r = dds::topics::kSwarm.reader(*p);
  auto plan_w = dds::topics::kPlan.writer(*p);

  // 1. The true initial states: every chunk of step 0.
  std::vector<core::VehicleState> initial(n);
  std::vector<char> have_chunk(chunks, 0);
  std::size_t have = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(o.start_timeout_s);
  while (have < chunks) {
    if (stop.load()) return node::kExitInterrupted;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::fprintf(stderr,
                   "kairos-planner: no initial swarm state from kairos-sim within %.0f s on domain %d (%zu of %zu chunk(s)); "
                   "is kairos-sim running with --agents %zu?\n",
                   o.start_timeout_s, o.domain, have, chunks, n);
      return node::kExitMiddleware;
    }
    swarm_r.wait_for_data(50ms);
    while (auto sw = swarm_r.take_one()) {
      if (sw->step != 0) continue;
      if (sw->n_total != n) {
        std::fprintf(stderr, "kairos-planner: the sim flies %u vehicles but this planner was started with --agents %zu\n",
                     sw->n_total, n);
        return node::kExitUsage;
      }
      if (sw->chunk >= chunks || have_chunk[sw->chunk]) continue;
      for (std::size_t j = 0, count = wire::swarm_count(*sw); j < count; ++j) {
        const msg::SwarmVehicle& v = sw->vehicles[j];
        if (v.id < n) initial[v.id] = wire::from_swarm_vehicle(v);
      }
      have_chunk[sw->chunk] = 1;
      ++have;
    }
  }

  // 2. The plans, exactly as in process, one Plan instance per vehicle.
  const plan::PlanResult plans = scenario::make_plans(s, initial);
  wire::PlanHeader h;
  h.n_vehicles = static_cast<std::uint32_t>(n);
  for (const auto& vp : plans.vehicles) {
    h.target_w = s.mission == scenario::MissionType::kCatch ? s.catch_mission.target_w : vp.contact_w;
    plan_w.write(wire::to_msg(vp, h));
  }
  const double plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "kairos-planner: %zu plan(s) published %.2f s after start (ring radius %.3f m)\n", n, plan_s,
               plans.ring_radius_m);

  // 3. Watch the swarm: arrival error at t_b from the sample of the t_b step (or the nearest one).
  const double t_b = plans.vehicles.front().phases.empty() ? 0.0 : plans.vehicles.front().phases.front().t_tbg_end_s;
  const std::uint64_t k_tb = static_cast<std::uint64_t>(std::llround(t_b / s.dt_s));
  std::vector<Arrival> arr(n);
  std::string end_reason = "completed";
  auto last_sample = std::chrono::steady_clock::now();
  bool ended = false;
  std::uint64_t last_step_seen = 0;
  // Ended once every vehicle was seen at the last step: sharded sims
  // (kairos-sim --shard) each send their own vehicles and finish apart.
  std::vector<char> at_end(n, 0);
  std::size_t at_end_count = 0;
  while (!ended) {
    if (stop.load()) {
      end_reason = "interrupted";
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_sample > std::chrono::duration<double>(o.idle_timeout_s)) {
      end_reason = "sim gone (no swarm state for " + std::to_string(static_cast<int>(o.idle_timeout_s)) + " s)";
      break;
    }
    if (!swarm_r.wait_for_data(50ms)) continue;
    while (auto sw = swarm_r.take_one()) {
      last_sample = std::chrono::steady_clock::now();
      last_step_seen = std::max(last_step_seen, sw->step);
      for (std::size_t j = 0, count = wire::swarm_count(*sw); j < count; ++j) {
        const msg::SwarmVehicle& v = sw->vehicles[j];
        if (v.id >= n) continue;
        if (sw->step >= steps && !at_end[v.id]) {
          at_end[v.id] = 1;
          ++at_end_count;
        }
        Arrival& a = arr[v.id];
        const auto dist = [&](std::uint64_t st) { return st > k_tb ? st - k_tb : k_tb - st; };
        if (!a.seen || dist(sw->step) < dist(a.step)) {
          a.seen = true;
          a.step = sw->step;
          a.alive = v.alive != 0;
          const Eigen::Vector3d pos(v.p_w[0], v.p_w[1], v.p_w[2]);
          a.error_m = (pos - plans.vehicles[v.id].contact_w).norm();
        }
      }
      if (at_end_count == n) ended = true;
    }
  }

  // 4. Report.
  const double limit = s.success.arrival_error_max_m;
  bool ok = true;
  nlohmann::json j;
  j["scenario"] = s.name;
  j["agents"] = n;
  j["dds"] = dds::to_string(o.vendor);
  j["t_b_s"] = t_b;
  j["t_b_step"] = k_tb;
  j["arrival_error_max_m"] = std::isfinite(limit) ? nlohmann::json(limit) : nlohmann::json(nullptr);
  j["plan_published_after_s"] = plan_s;
  j["ring_radius_m"] = plans.ring_radius_m;
  j["last_step_seen"] = last_step_seen;
  j["end_reason"] = end_reason;
  nlohmann::json vs = nlohmann::json::array();
  std::printf("kairos-planner: arrival at t_b = %.3f s (step %llu), %s\n", t_b, static_cast<unsigned long long>(k_tb),
              end_reason.c_str());
  for (std::size_t i = 0; i < n; ++i) {
    const Arrival& a = arr[i];
    const bool exact = a.seen && a.step == k_tb;
    const bool pass = a.seen && a.error_m <= limit;
    ok = ok && pass;
    nlohmann::json v;
    v["id"] = i;
    v["arrival_error_m"] = a.seen ? nlohmann::json(a.error_m) : nlohmann::json(nullptr);
    v["sample_step"] = a.seen ? nlohmann::json(a.step) : nlohmann::json(nullptr);
    v["sample"] = !a.seen ? "none" : exact ? "t_b step" : "nearest step (t_b sample lost)";
    v["alive"] = a.alive;
    v["ok"] = pass;
    vs.push_back(v);
    if (n <= 10 || i < 8) {
      if (a.seen)
        std::printf("  vehicle %zu: e(t_b) = %.3f mm (%s%s)%s\n", i, a.error_m * 1e3,
                    exact ? "sample of the t_b step" : "nearest sample, step ", exact ? "" : std::to_string(a.step).c_str(),
                    pass ? "" : "  ABOVE LIMIT");
      else
        std::printf("  vehicle %zu: no swarm sample\n", i);
    }
  }
  j["vehicles"] = vs;
  j["success"] = ok;
  try {
    write_json(o.out_dir + "/planner.json", j);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-planner: %s\n", e.what());
  }
  std::fflush(stdout);
  plan_w.wait_for_acks(200ms);
  if (end_reason == "interrupted") return node::kExitInterrupted;
  return ok ? node::kExitOk : node::kExitCriteria;
}

}  // namespace kairos::planner_node
