// `kairos`: the launcher. `kairos run SCENARIO` runs a scenario and writes a
// run directory (metrics.json, trajectory.csv, plot.png, logs).
#include <signal.h>
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "exit_codes.hpp"
#include "inprocess.hpp"
#include "kairos/scenario/scenario.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

bool make_dirs(const std::string& path) {
  std::string cur;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!cur.empty() && mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) return false;
    }
    if (i < path.size()) cur += path[i];
  }
  return true;
}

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
  run->add_flag("--no-plot", no_plot, "do not render plot.png");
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
    if (!make_dirs(opt.out_dir)) {
      std::fprintf(stderr, "kairos: cannot create run directory '%s': %s (choose another with --out)\n",
                   opt.out_dir.c_str(), std::strerror(errno));
      return launch::kExitUsage;
    }
    (void)inprocess;  // the only mode until the distributed processes exist
    return launch::run_inprocess(s, opt, g_stop);
  } catch (const scenario::ScenarioError& e) {
    std::fprintf(stderr, "kairos: %s\n", e.what());
    return launch::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos: error: %s\n", e.what());
    return launch::kExitMiddleware;
  }
}
