// `kairos`: the launcher. `kairos run SCENARIO` runs a scenario and writes a
// run directory (metrics.json, trajectory.csv, plot.png, logs); `kairos sweep
// SCENARIO` flies its robustness sweep (sweep_cmd.hpp); `kairos replay FILE.mcap`
// republishes a recording (replay_player.hpp).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "distributed.hpp"
#include "inprocess.hpp"
#include "kairos/dds/dds.hpp"
#include "kairos/node/common.hpp"
#include "kairos/node/exit_codes.hpp"
#include "kairos/scenario/scenario.hpp"
#include "replay_player.hpp"
#include "shards.hpp"
#include "shm.hpp"
#include "sweep_cmd.hpp"
#include "kairos/security/security.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using namespace kairos;
  if (argc >= 2 && std::string(argv[1]) == "security") return security::cli_main(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "replay") return launch::replay_main(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "shm") return launch::shm::shm_main(argc - 1, argv + 1);
  if (argc >= 2 && std::string(argv[1]) == "merge-shards") return launch::merge_shards_main(argc - 1, argv + 1);
  auto parsed = launch::parse_args(argc, argv, std::cout, std::cerr);
  if (const int* rc = std::get_if<int>(&parsed)) return *rc;
  launch::Cli& cli = std::get<launch::Cli>(parsed);
  const std::string& scenario_path = cli.scenario_path;
  launch::RunOptions& opt = cli.opt;
  launch::DistributedOptions& dist = cli.dist;
  opt.progress = isatty(fileno(stderr));

  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  try {
    if (cli.sweep) return launch::run_sweep(cli.sweep_cli, g_stop);
    if (cli.inprocess && cli.dist.playout_steps > 0) {
      std::fprintf(stderr, "kairos: --playout-steps is for DDS runs (in process there is no network delay); drop one of the two\n");
      return node::kExitUsage;
    }
    if (cli.inprocess && dist.sims > 1) {
      std::fprintf(stderr, "kairos: --sims shards the DDS sim and --inprocess has none (drop one of them)\n");
      return node::kExitUsage;
    }
    if (!cli.inprocess && opt.delay_steps) {
      std::fprintf(stderr, "kairos: --delay-steps needs --inprocess (over DDS use --playout-steps; the delay is the network's)\n");
      return node::kExitUsage;
    }
    if (cli.inprocess && !dist.secure_dir.empty()) {
      std::fprintf(stderr, "kairos: --secure protects DDS traffic and --inprocess has none (drop one of them)\n");
      return node::kExitUsage;
    }
    if (!cli.inprocess && !dist.secure_dir.empty() && opt.record) {
      std::fprintf(stderr, "kairos: --record over DDS does not support --secure yet (kairos-record has no identity); drop one of them\n");
      return node::kExitUsage;
    }
    scenario::Scenario s = scenario::load(scenario_path);
    if (!cli.controller.empty()) s.controller.type = *control::parse_controller_type(cli.controller);
    dist.controller = cli.controller;
    if (opt.out_dir.empty()) opt.out_dir = "runs/" + s.name;
    if (!kairos::node::make_dirs(opt.out_dir)) {
      std::fprintf(stderr, "kairos: cannot create run directory '%s': %s (choose another with --out)\n",
                   opt.out_dir.c_str(), std::strerror(errno));
      return node::kExitUsage;
    }
    if (cli.inprocess) {
      const int rc = launch::run_inprocess(s, opt, g_stop);
      launch::print_summary(opt.out_dir);
      return rc;
    }
    // Vendors are checked here so that a typo is one line, not N failing children.
    for (const std::string* v : {&dist.dds, &dist.dds_sim, &dist.dds_planner, &dist.dds_agents})
      if (!v->empty() || v == &dist.dds) dds::resolve_vendor(*v);
    const launch::RunSetup rs = launch::resolve(s, opt);
    if (const std::string err = launch::apply_run_flags(cli, rs.agents); !err.empty()) {
      std::fprintf(stderr, "kairos: %s\n", err.c_str());
      return node::kExitUsage;
    }
    char cwd[4096];
    dist.scenario_path = scenario_path[0] == '/' || !getcwd(cwd, sizeof cwd) ? scenario_path : std::string(cwd) + "/" + scenario_path;
    if (!dist.secure_dir.empty()) {
      std::vector<dds::Vendor> vendors;
      for (const std::string* v : {&dist.dds_sim, &dist.dds_planner, &dist.dds_agents})
        vendors.push_back(dds::resolve_vendor(v->empty() ? dist.dds : *v));
      if (const std::string err = security::check_run(dist.secure_dir, rs.agents, dist.domain, vendors); !err.empty()) {
        std::fprintf(stderr, "kairos: %s\n", err.c_str());
        return node::kExitUsage;
      }
      if (dist.secure_dir[0] != '/' && getcwd(cwd, sizeof cwd)) dist.secure_dir = std::string(cwd) + "/" + dist.secure_dir;
    }
    return launch::run_distributed(s, opt, dist, g_stop);
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "kairos: %s\n", e.what());
    return node::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos: %s\n", e.what());
    return node::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos: error: %s\n", e.what());
    return node::kExitMiddleware;
  }
}
