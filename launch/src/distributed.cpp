#include "distributed.hpp"
#include "shm.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "kairos/dds/discovery.hpp"
#include "kairos/node/common.hpp"
#include "kairos/security/security.hpp"
#include "kairos/node/exit_codes.hpp"
#include "discovery_plan.hpp"
#include "record_child.hpp"
#include "shards.hpp"
#include "supervisor.hpp"

namespace kairos::launch {

namespace {

std::string last_line(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  return last;
}

int fresh_domain(int max_id) {
  // Domain ids 0-232 are valid on both vendors; 0 is everyone's default, so
  // a run picks one of 1..232 from its pid and the clock.
  std::mt19937 rng(static_cast<unsigned>(getpid()) ^
                   static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()));
  return 1 + static_cast<int>(rng() % static_cast<unsigned>(max_id));
}

}  // namespace

void print_summary(const std::string& dir) {
  std::ifstream f(dir + "/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(f, nullptr, false);
  if (m.is_discarded() || !m.is_object()) {
    std::printf("kairos: no metrics.json in %s\n", dir.c_str());
    return;
  }
  const bool ok = m.value("success", false);
  const std::string mode = m.value("mode", std::string("?"));
  const std::string how = mode == "inprocess" ? "in process" : mode + " over " + m.value("dds", std::string("?"));
  std::printf("kairos: %s, %d vehicle(s), %s: %s\n", m.value("scenario", "?").c_str(), m.value("agents", 0), how.c_str(),
              ok ? "success" : ("FAILED: " + m.value("failure", std::string("?"))).c_str());
  int shown = 0;
  for (const auto& v : m["vehicles"]) {
    if (++shown > 8) {
      std::printf("  ... (%zu vehicles in metrics.json)\n", m["vehicles"].size());
      break;
    }
    const double e = v["arrival_error_m"].is_number() ? v["arrival_error_m"].get<double>() * 1e3 : -1.0;
    std::printf("  vehicle %d: e(t_b) = %.3f mm, RMS after t_b = %.3f mm, flips = %d", v.value("id", 0), e,
                v.value("rms_error_after_tb_m", 0.0) * 1e3, v.value("full_flips", 0));
    if (v.value("late_commands", 0) || v.value("missing_commands", 0))
      std::printf(", late %d, missing %d", v.value("late_commands", 0), v.value("missing_commands", 0));
    if (v.value("lost", false)) std::printf(", LOST at %.3f s: %s", v.value("lost_at_s", 0.0), v.value("lost_reason", std::string()).c_str());
    std::printf("\n");
  }
  if (m.value("agents", 0) > 1 && m["min_separation_m"].is_number())
    std::printf("  min separation = %.3f m (safety distance %.3f m)\n", m["min_separation_m"].get<double>(),
                m.value("safety_distance_m", 0.0));
  const double wall = m.value("wall_s", 0.0);
  std::printf("  %.1f s simulated in %.2f s (%.1fx real time); run directory: %s\n", m.value("sim_s", 0.0), wall,
              wall > 0 ? m.value("sim_s", 0.0) / wall : 0.0, dir.c_str());
}

int run_distributed(const scenario::Scenario& s, const RunOptions& o, const DistributedOptions& d,
                    const std::atomic<bool>& stop) {
  const RunSetup rs = resolve(s, o);
  if (!s.joins.empty()) {
    std::fprintf(stderr, "kairos: %s has late joiners (section joins), which only the in-process run flies so far: add --inprocess\n",
                 s.path.c_str());
    return node::kExitUsage;
  }
  if (s.replans() && d.sims > 1) {
    std::fprintf(stderr, "kairos: %s re-plans (a moving target or faults): fly it with one sim (drop --sims)\n", s.path.c_str());
    return node::kExitUsage;
  }
  const int max_fresh = d.secure_dir.empty() ? dds::kMaxDomainId : security::kMaxSecureDomainId;
  // Peers discovery fixes ports: a fresh domain below the ephemeral port range.
  const int domain = d.domain >= 0 ? d.domain
                                   : fresh_domain(d.discovery == "multicast" ? max_fresh
                                                                             : std::min(max_fresh, dds::max_domain_below_ephemeral_ports()));
  std::string disc_error;
  const DiscoveryPlan disc = plan_discovery({d.discovery, d.peers, d.sims, rs.agents, domain, d.only_set, !d.secure_dir.empty(), d.domain >= 0},
                                            &disc_error);
  if (!disc_error.empty()) {
    std::fprintf(stderr, "kairos: %s\n", disc_error.c_str());
    return node::kExitUsage;
  }
  if (!disc.peers) {  // multicast: no child inherits a static setting from this shell
    ::unsetenv(dds::kDiscoveryIndexEnv);
    ::unsetenv(dds::kDiscoveryPeersEnv);
  }
  const std::string bin = node::self_dir();
  const std::string logs = o.out_dir + "/logs";
  if (!node::make_dirs(logs)) {
    std::fprintf(stderr, "kairos: cannot create %s\n", logs.c_str());
    return node::kExitUsage;
  }
  auto vendor = [&](const std::string& specific) { return !specific.empty() ? specific : d.dds; };
  shm::RunTransport transport;  // outlives the children (declared before the supervisor)
  try {
    transport = shm::run_transport(d.transport, kDefaultTransport,
                                   {dds::resolve_vendor(vendor(d.dds_sim)), dds::resolve_vendor(vendor(d.dds_planner)),
                                    dds::resolve_vendor(vendor(d.dds_agents))});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos: %s\n", e.what());
    return node::kExitUsage;
  }
  if (!transport.error.empty()) {
    std::fprintf(stderr, "kairos: %s\n", transport.error.c_str());
    return node::kExitMiddleware;
  }
  auto common = [&](const std::string& v) {
    std::vector<std::string> a{"--scenario", d.scenario_path, "--domain", std::to_string(domain), "--transport",
                               dds::to_string(transport.transport)};
    if (!v.empty()) a.insert(a.end(), {"--dds", v});
    if (!d.secure_dir.empty()) a.insert(a.end(), {"--secure", d.secure_dir});
    return a;
  };
  // Each child's start bound: sim and planner name it --start-timeout-s,
  // the agent --plan-timeout-s (its start is the wait for its plan).
  auto start_bound = [&](std::vector<std::string>& a, const char* flag) {
    if (d.start_timeout_s > 0) a.insert(a.end(), {flag, std::to_string(d.start_timeout_s)});
  };
  // Bounded supervision: a lockstep run slower than 1/20 real time, or a
  // real-time run 3x late, is a hung run.
  const double budget = d.timeout_s > 0 ? d.timeout_s
                                        : 120.0 + d.start_timeout_s +
                                              (d.mode == "realtime" ? 3.0 * s.duration_s / d.rate : 20.0 * s.duration_s);
  Supervisor sup;
  std::size_t planner = SIZE_MAX, recorder = SIZE_MAX;
  std::vector<std::size_t> sims;  // the kairos-sim children (M > 1: shard S of M, run directory shard_dir(S))
  std::vector<std::size_t> agents;
  try {
    if (o.record) {
      const RecordChild rc{bin, d.dds, domain, o.out_dir, rs.agents, budget,
                           discovery_env(disc, recorder_participant_index(disc), true)};
      recorder = start_recorder(sup, rc, logs);
    }
    for (std::size_t sh = 0; sh < d.sims; ++sh) {
      if (d.only_set && !d.only_sim && !d.only_sims.count(sh)) continue;
      const bool sharded = d.sims > 1;
      std::vector<std::string> a{bin + "/kairos-sim"};
      const auto c = common(vendor(d.dds_sim));
      a.insert(a.end(), c.begin(), c.end());
      a.insert(a.end(), {"--agents", std::to_string(rs.agents), "--seed", std::to_string(rs.seed), "--mode", d.mode,
                         "--rate", std::to_string(d.rate), "--out", sharded ? shard_dir(o.out_dir, sh) : o.out_dir});
      if (sharded) a.insert(a.end(), {"--shard", std::to_string(sh) + "/" + std::to_string(d.sims)});
      if (o.log_hz > 0) a.insert(a.end(), {"--log-hz", std::to_string(o.log_hz)});
      if (d.playout_steps > 0) a.insert(a.end(), {"--playout-steps", std::to_string(d.playout_steps)});
      start_bound(a, "--start-timeout-s");
      const std::string name = sharded ? "sim-" + std::to_string(sh) : "sim";
      sims.push_back(sup.spawn(name, a, logs + "/" + name + ".log", discovery_env(disc, sim_participant_index(disc, sh), true)));
    }
    if (!d.only_set || d.only_planner) {
      std::vector<std::string> a{bin + "/kairos-planner"};
      const auto c = common(vendor(d.dds_planner));
      a.insert(a.end(), c.begin(), c.end());
      a.insert(a.end(), {"--agents", std::to_string(rs.agents), "--out", o.out_dir});
      start_bound(a, "--start-timeout-s");
      planner = sup.spawn("planner", a, logs + "/planner.log", discovery_env(disc, planner_participant_index(disc), true));
    }
    for (std::size_t i = 0; i < rs.agents; ++i) {
      if (d.only_set && !d.only_agents.count(i)) continue;
      std::vector<std::string> a{bin + "/kairos-agent", "--id", std::to_string(i)};
      const auto c = common(vendor(d.dds_agents));
      a.insert(a.end(), c.begin(), c.end());
      if (d.playout_steps > 0) a.insert(a.end(), {"--playout-steps", std::to_string(d.playout_steps)});
      if (d.faults.count(i)) a.insert(a.end(), {"--fault", d.faults.at(i)});
      if (!d.controller.empty()) a.insert(a.end(), {"--controller", d.controller});
      start_bound(a, "--plan-timeout-s");
      agents.push_back(sup.spawn("agent-" + std::to_string(i), a, logs + "/agent-" + std::to_string(i) + ".log",
                                 discovery_env(disc, agent_participant_index(disc, i), false)));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos: %s\n", e.what());
    return node::kExitMiddleware;
  }
  if (o.progress || d.only_set || d.discovery != "auto")
    std::fprintf(stderr, "kairos: domain %d, %zu process(es) started, %s discovery (%s); logs in %s\n", domain,
                 sup.children().size(), disc.peers ? "peers" : "multicast", disc.why.c_str(), logs.c_str());

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(budget);
  int code = node::kExitOk;
  std::string fatal;
  for (;;) {
    sup.poll();
    if (stop.load()) {
      sup.stop_all(std::chrono::milliseconds(1500));
      // No plot here: Ctrl-C means stop now; `/usr/bin/python3 tools/plot_run.py DIR` renders it later.
      std::fprintf(stderr, "kairos: interrupted; every process stopped, data so far kept in %s\n", o.out_dir.c_str());
      return node::kExitInterrupted;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      fatal = "run exceeded its " + std::to_string(static_cast<int>(budget)) + " s budget (raise --timeout-s); stopped";
      code = node::kExitMiddleware;
      break;
    }
    if (!sims.empty()) {
      bool running = false, failed = false;  // a failed shard ends the run: its vehicles are not flown
      for (std::size_t i : sims) {
        running |= sup.children()[i].running;
        failed |= !sup.children()[i].running && sup.children()[i].exit_code >= 2;
      }
      if (!running || failed) break;
      if (planner != SIZE_MAX && !sup.children()[planner].running && sup.children()[planner].exit_code >= 2) {
        fatal = "planner failed (exit " + std::to_string(sup.children()[planner].exit_code) +
                "): " + last_line(sup.children()[planner].log_path);
        code = node::kExitMiddleware;
        break;
      }
    } else {
      bool running = false;  // the recorder runs until the others are done
      for (std::size_t i = 0; i < sup.children().size(); ++i) running |= i != recorder && sup.children()[i].running;
      if (!running) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (fatal.empty() && !sims.empty()) {
    for (std::size_t i : sims) {
      const Child& c = sup.children()[i];
      if (c.running) continue;  // another shard failed first
      if (c.exit_code == node::kExitOk || c.exit_code == node::kExitCriteria) {
        code = std::max(code, c.exit_code);
      } else if (fatal.empty()) {
        code = c.exit_code == node::kExitUsage ? node::kExitUsage : node::kExitMiddleware;
        fatal = "kairos-" + c.name + " failed (exit " + std::to_string(c.exit_code) + "): " + last_line(c.log_path);
      }
    }
    // Let the planner report and the agents finish their last step.
    if (planner != SIZE_MAX) sup.wait(planner, std::chrono::milliseconds(5000));
    for (std::size_t a : agents) sup.wait(a, std::chrono::milliseconds(2000));
  }
  if (recorder != SIZE_MAX)
    if (std::string e = stop_recorder(sup, recorder, std::chrono::milliseconds(10000)); !e.empty()) {
      if (fatal.empty()) fatal = e;
      code = std::max(code, static_cast<int>(node::kExitMiddleware));
    }
  sup.stop_all(std::chrono::milliseconds(1000));
  if (d.sims > 1 && sims.size() == d.sims && fatal.empty()) {  // every shard flew here: merge them into the run directory
    const MergeResult mr = merge_shards(o.out_dir);
    if (!mr.error.empty()) {
      fatal = "merging the " + std::to_string(d.sims) + " shards: " + mr.error;
      code = node::kExitMiddleware;
    } else {
      code = mr.success && !mr.any_lost ? node::kExitOk : node::kExitCriteria;
    }
  }
  if (sims.empty() || sims.size() < d.sims) {  // no sim here, or only some shards (merged later: kairos merge-shards)
    for (std::size_t i = 0; i < sup.children().size(); ++i)
      if (i != recorder && sup.children()[i].exit_code != 0)
        code = std::max(code, sup.children()[i].exit_code == 1 ? 1 : 2);
    if (!fatal.empty()) std::fprintf(stderr, "kairos: %s\n", fatal.c_str());
    for (const Child& c : sup.children())
      std::printf("kairos: %s exited %d (log %s)\n", c.name.c_str(), c.exit_code, c.log_path.c_str());
    if (!sims.empty())
      std::printf("kairos: shard(s) written under %s/shards; once all %zu have flown, gather their shards/S directories "
                  "under one RUN_DIR/shards and run: kairos merge-shards RUN_DIR\n",
                  o.out_dir.c_str(), d.sims);
    return code;
  }

  // Add the launcher's view to metrics.json: every process, its exit and log.
  const std::string mpath = o.out_dir + "/metrics.json";
  std::ifstream in(mpath);
  nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
  in.close();
  if (m.is_object()) {
    nlohmann::json procs = nlohmann::json::array();
    for (const Child& c : sup.children())
      procs.push_back({{"name", c.name}, {"exit_code", c.exit_code}, {"log", c.log_path}});
    m["processes"] = procs;
    m["domain"] = domain;
    if (!fatal.empty()) m["launcher_error"] = fatal;
    std::ofstream out(mpath + ".tmp");
    out << m.dump(2) << '\n';
    out.close();
    std::rename((mpath + ".tmp").c_str(), mpath.c_str());
  }
  if (!fatal.empty()) std::fprintf(stderr, "kairos: %s\n", fatal.c_str());
  if (o.plot && m.is_object()) render_plot(o.out_dir);
  print_summary(o.out_dir);
  return code;
}

}  // namespace kairos::launch
