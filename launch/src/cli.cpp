#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <cstdint>
#include <ostream>
#include <sstream>

#include "kairos/node/common.hpp"

namespace kairos::launch {

namespace {
// User text quoted in an error message, with control characters shown as '?'
// so that the message stays one line.
std::string shown(std::string s) {
  for (char& ch : s)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
  return s;
}
}  // namespace

std::variant<Cli, int> parse_args(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  Cli c;
  CLI::App app{"kairos: time-parametrized cooperative quadrotor flight (quaternion SMC + TBG) over DDS"};
  app.require_subcommand(1);
  app.footer("Also: kairos replay FILE.mcap --domain D (republish a recording; kairos replay --help), kairos security (DDS Security files), kairos shm clean|status (shared-memory left-overs; docs/shm.md)");
  CLI::App* run = app.add_subcommand("run", "run a scenario and write its run directory");
  RunOptions& opt = c.opt;
  DistributedOptions& dist = c.dist;
  bool no_plot = false;
  std::string seed_text;
  run->add_option("scenario", c.scenario_path, "scenario file, e.g. scenarios/catch.yaml")->required();
  run->add_option("--agents,-n", opt.agents, "number of vehicles (default: the scenario's)")->check(CLI::Range(1, 100000));
  run->add_option("--seed", seed_text, "random seed for noise and spawned initial conditions (default: the scenario's)");
  run->add_option("--out", opt.out_dir, "run directory (default: runs/<scenario name>)");
  run->add_option("--log-hz", opt.log_hz, "trajectory.csv rows per simulated second (default: the scenario's; thinned for N > 16)")
      ->check(node::finite_positive());
  run->add_flag("--inprocess", c.inprocess, "plant, plan and controllers in this one process (no DDS)");
  run->add_option("--controller", c.controller, "smc_tbg (the paper's SMC + TBG) or lee (Lee SE(3)); overrides the scenario's controller.type")
      ->check(CLI::IsMember({"smc_tbg", "lee"}));
  run->add_option("--mode", dist.mode, "lockstep (deterministic, default) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  run->add_option("--rate", dist.rate, "realtime: sim seconds per wall second (default 1)")->check(node::finite_positive());
  run->add_option("--playout-steps", dist.playout_steps,
                  "DDS runs: the sim integrates each command N steps after the state it answers, the agents predict "
                  "over those N steps (turns network delay and jitter up to N steps into a known delay; default 0)")
      ->check(CLI::Range(0, 10000));
  run->add_option("--dds", dist.dds, "DDS vendor of every process: cyclone or fastdds (default: KAIROS_DDS, else cyclone)");
  run->add_option("--dds-sim", dist.dds_sim, "vendor of kairos-sim (mixed runs)");
  run->add_option("--dds-planner", dist.dds_planner, "vendor of kairos-planner (mixed runs)");
  run->add_option("--dds-agents", dist.dds_agents, "vendor of every kairos-agent (mixed runs)");
  node::add_transport_flag(*run, dist.transport, launch_transport_default_text());
  run->add_option("--domain", c.domain_text, "DDS domain id 0-232 (default: a fresh one per run; required with --only)");
  run->add_option("--only", c.only, "start only this host's share: sim,planner,agents=A-B (multi-machine runs); sim=S: shard S of --sims M");
  run->add_option("--sims", dist.sims, "M sharded sims, each integrating the vehicles i = S (mod M); trajectory.csv and "
                                       "metrics.json merged as one sim writes them (docs/distributed.md, \"Sharded sim\")")
      ->check(CLI::Range(1, 100000));
  run->add_option("--fault", c.faults, "test hook: ID:SPEC passes --fault SPEC to agent ID (e.g. 1:hang-at-step:2000)");
  run->add_option("--timeout-s", dist.timeout_s, "bound on the whole run [s] (default: derived from the scenario)");
  run->add_option("--start-timeout-s", dist.start_timeout_s,
                  "bound on the start of every process (discovery, handshakes, plans) [s] (default 60)")
      ->check(CLI::PositiveNumber);
  run->add_option("--discovery", dist.discovery,
                  "how the processes find each other: peers (fixed participant indices, unicast to the sim/planner/recorder "
                  "only), multicast, or auto (default: peers on one host or with --peers; docs/distributed.md)");
  run->add_option("--peers", dist.peers, "--discovery peers across hosts: every host's IPv4 address, comma separated, the same on every host");
  run->add_option("--secure", dist.secure_dir, "DDS Security: directory made by `kairos security init` (docs/security.md)");
  run->add_flag("--no-plot", no_plot, "do not render plot.png");
  run->add_flag("--record", opt.record, "write run.mcap (MCAP, opens in Foxglove) in the run directory: in process directly, else by kairos-record");
  run->add_option("--delay-steps", opt.delay_steps, "--inprocess: commands computed at step k applied at k + D (default 0)")
      ->check(CLI::Range(0, 100000));
  CLI::App* sweep = app.add_subcommand("sweep", "Monte Carlo robustness sweep of a scenario's controller, in process");
  add_sweep_options(*sweep, c.sweep_cli);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e, out, err);
    return rc == 0 ? 0 : node::kExitUsage;
  }
  if (!seed_text.empty()) {
    try {
      std::size_t used = 0;
      opt.seed = std::stoull(seed_text, &used);
      if (used != seed_text.size()) throw std::invalid_argument("trailing");
      opt.has_seed = true;
    } catch (const std::exception&) {
      err << "kairos: --seed '" << shown(seed_text) << "' is not a whole number (use e.g. --seed 7)\n";
      return node::kExitUsage;
    }
  }
  opt.plot = !no_plot;
  c.sweep = sweep->parsed();
  return c;
}

namespace {

std::string apply_run_flags_quoted(Cli& c, std::size_t agents);

}  // namespace

std::string apply_run_flags(Cli& c, std::size_t agents) {
  std::string e = apply_run_flags_quoted(c, agents);
  for (char& ch : e)  // the messages quote the user's words: one line whatever they hold
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
  return e;
}

namespace {

std::string apply_run_flags_quoted(Cli& c, std::size_t agents) {
  DistributedOptions& dist = c.dist;
  if (!c.domain_text.empty()) {
    std::size_t used = 0;
    int d = -1;
    try {
      d = std::stoi(c.domain_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != c.domain_text.size() || d < 0 || d > 232)
      return "--domain '" + shown(c.domain_text) + "' is not a DDS domain id (use 0-232)";
    dist.domain = d;
  }
  if (dist.sims > agents)
    return "--sims " + std::to_string(dist.sims) + " is more sims than the run's " + std::to_string(agents) +
           " vehicles (use at most --agents sims)";
  if (!c.only.empty()) {
    const std::string err = parse_only(c.only, agents, dist);
    if (!err.empty()) return err;
    if (dist.domain < 0) return "--only needs --domain N, the same on every host of the run";
  }
  for (const std::string& f : c.faults) {
    const auto colon = f.find(':');
    std::size_t id = 0;
    try {
      id = std::stoul(f.substr(0, colon));
    } catch (const std::exception&) {
      id = SIZE_MAX;
    }
    if (colon == std::string::npos || id >= agents)
      return "--fault '" + shown(f) + "' must be ID:SPEC with ID < " + std::to_string(agents);
    dist.faults[id] = f.substr(colon + 1);
  }
  return "";
}

}  // namespace

std::string parse_only(const std::string& spec, std::size_t n, DistributedOptions& d) {
  d.only_set = true;
  d.only_sim = d.only_planner = false;
  d.only_agents.clear();
  d.only_sims.clear();
  std::stringstream ss(spec);
  std::string part;
  while (std::getline(ss, part, ',')) {
    if (part == "sim") {
      d.only_sim = true;
    } else if (part.rfind("sim=", 0) == 0) {
      std::size_t s = 0;
      std::stringstream rs(part.substr(4));
      char extra = 0;
      if (!(rs >> s) || rs >> extra || part[4] == '-' || part[4] == '+')
        return "--only: '" + shown(part) + "' is not sim=S (S a shard of --sims M, 0-" + std::to_string(d.sims - 1) + ")";
      if (s >= d.sims)
        return "--only: sim=" + std::to_string(s) + " out of range: the run has --sims " + std::to_string(d.sims) + " (shards 0-" +
               std::to_string(d.sims - 1) + ")";
      d.only_sims.insert(s);
    } else if (part == "planner") {
      d.only_planner = true;
    } else if (part == "agents") {
      for (std::size_t i = 0; i < n; ++i) d.only_agents.insert(i);
    } else if (part.rfind("agents=", 0) == 0) {
      const std::string r = part.substr(7);
      std::size_t lo = 0, hi = 0;
      char dash = 0;
      std::stringstream rs(r);
      if (!(rs >> lo)) return "--only: '" + shown(part) + "' is not agents=A or agents=A-B";
      hi = lo;
      if (rs >> dash) {
        if (dash != '-' || !(rs >> hi)) return "--only: '" + shown(part) + "' is not agents=A or agents=A-B";
      }
      if (hi < lo || hi >= n)
        return "--only: agents " + shown(r) + " out of range: the run has " + std::to_string(n) + " agents (ids 0-" +
               std::to_string(n - 1) + ")";
      for (std::size_t i = lo; i <= hi; ++i) d.only_agents.insert(i);
    } else {
      return "--only: unknown part '" + shown(part) + "' (use sim, sim=S, planner, agents, agents=A-B)";
    }
  }
  return "";
}

}  // namespace kairos::launch
