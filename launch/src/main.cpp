// `kairos`: the launcher. `kairos run SCENARIO` runs a scenario and writes a
// run directory (metrics.json, trajectory.csv, plot.png, logs).
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "exit_codes.hpp"
#include "distributed.hpp"
#include "inprocess.hpp"
#include "kairos/dds/dds.hpp"
#include "kairos/node/common.hpp"
#include "kairos/scenario/scenario.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using namespace kairos;
  CLI::App app{"kairos: time-parametrized cooperative quadrotor flight (quaternion SMC + TBG) over DDS"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run a scenario and write its run directory");
  std::string scenario_path;
  launch::RunOptions opt;
  bool inprocess = false;
  bool no_plot = false;
  std::string seed_text;
  run->add_option("scenario", scenario_path, "scenario file, e.g. scenarios/catch.yaml")->required();
  run->add_option("--agents,-n", opt.agents, "number of vehicles (default: the scenario's)")->check(CLI::Range(1, 100000));
  run->add_option("--seed", seed_text, "random seed for noise and spawned initial conditions (default: the scenario's)");
  run->add_option("--out", opt.out_dir, "run directory (default: runs/<scenario name>)");
  run->add_option("--log-hz", opt.log_hz, "trajectory.csv rows per simulated second (default: the scenario's; thinned for N > 16)")
      ->check(CLI::PositiveNumber);
  run->add_flag("--inprocess", inprocess, "plant, plan and controllers in this one process (no DDS)");
  launch::DistributedOptions dist;
  std::string only, domain_text;
  std::vector<std::string> faults;
  run->add_option("--mode", dist.mode, "lockstep (deterministic, default) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  run->add_option("--rate", dist.rate, "realtime: sim seconds per wall second (default 1)")->check(CLI::PositiveNumber);
  run->add_option("--dds", dist.dds, "DDS vendor of every process: cyclone or fastdds (default: KAIROS_DDS, else cyclone)");
  run->add_option("--dds-sim", dist.dds_sim, "vendor of kairos-sim (mixed runs)");
  run->add_option("--dds-planner", dist.dds_planner, "vendor of kairos-planner (mixed runs)");
  run->add_option("--dds-agents", dist.dds_agents, "vendor of every kairos-agent (mixed runs)");
  run->add_option("--domain", domain_text, "DDS domain id 0-232 (default: a fresh one per run; required with --only)");
  run->add_option("--only", only, "start only this host's share: sim,planner,agents=A-B (multi-machine runs)");
  run->add_option("--fault", faults, "test hook: ID:SPEC passes --fault SPEC to agent ID (e.g. 1:hang-at-step:2000)");
  run->add_option("--timeout-s", dist.timeout_s, "bound on the whole run [s] (default: derived from the scenario)");
  run->add_flag("--no-plot", no_plot, "do not render plot.png");
  run->add_flag("--record", opt.record, "write run.mcap (MCAP, opens in Foxglove) in the run directory; --inprocess only for now");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : launch::kExitUsage;
  }
  if (!seed_text.empty()) {
    try {
      std::size_t used = 0;
      opt.seed = std::stoull(seed_text, &used);
      if (used != seed_text.size()) throw std::invalid_argument("trailing");
      opt.has_seed = true;
    } catch (const std::exception&) {
      std::fprintf(stderr, "kairos: --seed '%s' is not a whole number (use e.g. --seed 7)\n", seed_text.c_str());
      return launch::kExitUsage;
    }
  }
  opt.plot = !no_plot;
  opt.progress = isatty(fileno(stderr));

  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  try {
    const scenario::Scenario s = scenario::load(scenario_path);
    if (opt.out_dir.empty()) opt.out_dir = "runs/" + s.name;
    if (!kairos::node::make_dirs(opt.out_dir)) {
      std::fprintf(stderr, "kairos: cannot create run directory '%s': %s (choose another with --out)\n",
                   opt.out_dir.c_str(), std::strerror(errno));
      return launch::kExitUsage;
    }
    if (inprocess) {
      const int rc = launch::run_inprocess(s, opt, g_stop);
      launch::print_summary(opt.out_dir);
      return rc;
    }
    if (opt.record) {
      std::fprintf(stderr, "kairos: --record needs --inprocess (recording a DDS run is not implemented yet)\n");
      return launch::kExitUsage;
    }
    // Vendors are checked here so that a typo is one line, not N failing children.
    for (const std::string* v : {&dist.dds, &dist.dds_sim, &dist.dds_planner, &dist.dds_agents})
      if (!v->empty() || v == &dist.dds) dds::resolve_vendor(*v);
    if (!domain_text.empty()) {
      std::size_t used = 0;
      int d = -1;
      try {
        d = std::stoi(domain_text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != domain_text.size() || d < 0 || d > 232) {
        std::fprintf(stderr, "kairos: --domain '%s' is not a DDS domain id (use 0-232)\n", domain_text.c_str());
        return launch::kExitUsage;
      }
      dist.domain = d;
    }
    const launch::RunSetup rs = launch::resolve(s, opt);
    if (!only.empty()) {
      const std::string err = launch::parse_only(only, rs.agents, dist);
      if (!err.empty()) {
        std::fprintf(stderr, "kairos: %s\n", err.c_str());
        return launch::kExitUsage;
      }
      if (dist.domain < 0) {
        std::fprintf(stderr, "kairos: --only needs --domain N, the same on every host of the run\n");
        return launch::kExitUsage;
      }
    }
    for (const std::string& f : faults) {
      const auto colon = f.find(':');
      std::size_t id = 0;
      try {
        id = std::stoul(f.substr(0, colon));
      } catch (const std::exception&) {
        id = SIZE_MAX;
      }
      if (colon == std::string::npos || id >= rs.agents) {
        std::fprintf(stderr, "kairos: --fault '%s' must be ID:SPEC with ID < %zu\n", f.c_str(), rs.agents);
        return launch::kExitUsage;
      }
      dist.faults[id] = f.substr(colon + 1);
    }
    char cwd[4096];
    dist.scenario_path = scenario_path[0] == '/' || !getcwd(cwd, sizeof cwd) ? scenario_path : std::string(cwd) + "/" + scenario_path;
    return launch::run_distributed(s, opt, dist, g_stop);
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "kairos: %s\n", e.what());
    return launch::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos: %s\n", e.what());
    return launch::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos: error: %s\n", e.what());
    return launch::kExitMiddleware;
  }
}
