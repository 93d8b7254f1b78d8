// kairos-sim: the plant process (see sim_node.hpp).
//
//   kairos-sim --scenario F --agents N [--seed S] [--mode lockstep|realtime] [--rate R]
//              [--dds V] [--domain D] --out DIR [--start-timeout-s 60] [--step-timeout-ms 2000] [--log-hz H]
//              [--playout-steps N] [--shard S/M]
//
// Writes DIR/trajectory.csv and DIR/metrics.json. Exit codes: 0 success,
// 1 a success criterion failed or a vehicle was lost, 2 middleware / start
// timeout, 3 usage, 130 SIGINT/SIGTERM (files written up to that point).
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "kairos/node/common.hpp"
#include "kairos/scenario/sim.hpp"
#include "kairos/security/security.hpp"
#include "sim_node.hpp"

int main(int argc, char** argv) {
  using namespace kairos;
  node::mark_process_start();
  CLI::App app{"kairos-sim: the quadrotor plant (rigid bodies, disturbance, sensors) over DDS", "kairos-sim"};
  std::string scenario_path, seed_text, shard_text, mode = "lockstep";
  std::size_t agents = 0;
  node::DdsFlags dds_flags;
  sim_node::SimOptions o;
  app.add_option("--scenario", scenario_path, "scenario file, e.g. scenarios/catch.yaml")->required();
  app.add_option("--agents", agents, "number of vehicles")->required()->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed_text, "random seed (default: the scenario's)");
  app.add_option("--mode", mode, "lockstep (deterministic, default) | realtime (wall clock, zero-order hold)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--rate", o.rate, "realtime: sim seconds per wall second (default 1)")->check(node::finite_positive());
  node::add_dds_flags(app, dds_flags);
  app.add_option("--out", o.out_dir, "run directory (trajectory.csv, metrics.json)")->required();
  app.add_option("--start-timeout-s", o.start_timeout_s, "give up when plan and agents are not ready within this (default 60)")
      ->check(node::finite_positive());
  app.add_option("--step-timeout-ms", o.step_timeout_ms, "a vehicle silent this long is lost (agent hung; default 2000)")
      ->check(CLI::Range(1, 3600000));
  app.add_option("--latency-out", o.latency_out,
                 "lockstep: write every vehicle-step's round trip (state written -> answering command received) as CSV "
                 "step,vehicle,rtt_ns to this file at the end (kairos-bench latency)");
  app.add_option("--playout-steps", o.playout_steps,
                 "playout delay: step k integrates the command answering state k - N, so network jitter up to N steps "
                 "becomes a fixed, known delay (give the agents the same --playout-steps; default 0: none); realtime: a held "
                 "command more than 32 steps past its playout step gives thrust only, no torque")
      ->check(CLI::Range(0, 10000));
  app.add_option("--log-hz", o.log_hz, "trajectory.csv rows per simulated second (default: the scenario's, thinned for N > 16)")
      ->check(node::finite_positive());
  app.add_option("--shard", shard_text,
                 "S/M: this sim is shard S of M and integrates only vehicles i = S (mod M) (kairos run --sims M starts "
                 "all M; docs/distributed.md, \"Sharded sim\"); default 0/1: every vehicle");
  if (const int rc = node::parse_cli(app, argc, argv); rc >= 0) return rc;
  if (!shard_text.empty()) {
    std::string why;
    if (!sim_node::parse_shard(shard_text, agents, o.shard, why)) {
      for (char& ch : why)  // one line whatever the user typed
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
      std::fprintf(stderr, "kairos-sim: %s\n", why.c_str());
      return node::kExitUsage;
    }
  }
  const auto& stop = node::install_stop_handlers();
  try {
    o.scenario = scenario::load_sim(scenario_path);
    o.agents = agents;
    o.seed = o.scenario.seed;
    if (!seed_text.empty()) {
      std::size_t used = 0;
      try {
        o.seed = std::stoull(seed_text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != seed_text.size() || seed_text[0] == '-') {
        std::fprintf(stderr, "kairos-sim: --seed '%s' is not a whole number (use e.g. --seed 7)\n", seed_text.c_str());
        return node::kExitUsage;
      }
    }
    o.mode = mode == "realtime" ? sim_node::Mode::kRealtime : sim_node::Mode::kLockstep;
    o.vendor = dds::resolve_vendor(dds_flags.dds);
    o.domain = dds_flags.domain;
    o.security = node::security_for(dds_flags, security::sim_identity(), agents);
    o.trace = std::getenv("KAIROS_SIM_DEBUG") != nullptr;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-sim: %s\n", e.what());
    return node::kExitUsage;
  }
  if (!node::make_dirs(o.out_dir)) {
    std::fprintf(stderr, "kairos-sim: cannot create run directory '%s': %s (choose another with --out)\n", o.out_dir.c_str(),
                 std::strerror(errno));
    return node::kExitUsage;
  }
  try {
    sim_node::SimNode n(std::move(o), stop);
    return n.run();
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "kairos-sim: %s\n", e.what());
    return node::kExitUsage;
  } catch (const dds::SecurityError& e) {
    std::fprintf(stderr, "kairos-sim: %s (check --secure %s: kairos security check)\n", e.what(), dds_flags.secure.c_str());
    return node::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos-sim: middleware error: %s\n", e.what());
    return node::kExitMiddleware;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-sim: error: %s\n", e.what());
    return node::kExitMiddleware;
  }
}
