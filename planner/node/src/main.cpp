// kairos-planner: the mission planner process (see planner_node.hpp).
//
//   kairos-planner --scenario F --agents N [--dds V] [--domain D] --out DIR [--start-timeout-s 60]
//
// Writes DIR/planner.json. Exit codes: 0 every e(t_b) within the scenario's
// success.arrival_error_max_m, 1 otherwise, 2 middleware / no sim, 3 usage, 130 signal.
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "kairos/node/common.hpp"
#include "kairos/security/security.hpp"
#include "planner_node.hpp"

int main(int argc, char** argv) {
  using namespace kairos;
  node::mark_process_start();
  CLI::App app{"kairos-planner: meeting points and times for the swarm; watches the arrival at t_b", "kairos-planner"};
  std::string scenario_path;
  node::DdsFlags dds_flags;
  planner_node::PlannerOptions o;
  app.add_option("--scenario", scenario_path, "scenario file, e.g. scenarios/catch.yaml")->required();
  app.add_option("--agents", o.agents, "number of vehicles")->required()->check(CLI::Range(1, 100000));
  node::add_dds_flags(app, dds_flags);
  app.add_option("--out", o.out_dir, "run directory (planner.json)")->required();
  app.add_option("--start-timeout-s", o.start_timeout_s, "give up when the sim's initial states do not arrive within this (default 60)")
      ->check(node::finite_positive());
  app.add_option("--idle-timeout-s", o.idle_timeout_s, "the sim is gone when no swarm state arrives for this long (default 10)")
      ->check(node::finite_positive());
  if (const int rc = node::parse_cli(app, argc, argv); rc >= 0) return rc;
  const auto& stop = node::install_stop_handlers();
  try {
    o.scenario = scenario::load_core(scenario_path);
    o.vendor = dds::resolve_vendor(dds_flags.dds);
    o.domain = dds_flags.domain;
    o.security = node::security_for(dds_flags, security::planner_identity());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-planner: %s\n", e.what());
    return node::kExitUsage;
  }
  if (!node::make_dirs(o.out_dir)) {
    std::fprintf(stderr, "kairos-planner: cannot create run directory '%s': %s\n", o.out_dir.c_str(), std::strerror(errno));
    return node::kExitUsage;
  }
  try {
    return planner_node::run(o, stop);
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "kairos-planner: %s\n", e.what());
    return node::kExitUsage;
  } catch (const dds::SecurityError& e) {
    std::fprintf(stderr, "kairos-planner: %s (check --secure %s: kairos security check)\n", e.what(), dds_flags.secure.c_str());
    return node::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos-planner: middleware error: %s\n", e.what());
    return node::kExitMiddleware;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-planner: error: %s\n", e.what());
    return node::kExitMiddleware;
  }
}
