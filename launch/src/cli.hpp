// The `kairos` command line, parsed without side effects: nothing exits the
// process and nothing is printed except to the streams given, so main() and
// the fuzz target (fuzz/cli_fuzz.cpp) run the same code.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <variant>
#include <vector>

#include "distributed.hpp"
#include "inprocess.hpp"
#include "sweep_cli.hpp"

namespace kairos::launch {

struct Cli {
  std::string scenario_path;
  RunOptions opt;
  DistributedOptions dist;
  bool inprocess = false;
  std::string only, domain_text;  ///< checked against the run by apply_run_flags
  std::vector<std::string> faults;
  bool sweep = false;  ///< `kairos sweep` (its options in sweep_cli) rather than `kairos run`
  SweepCli sweep_cli;
  std::string controller;  ///< --controller: smc_tbg | lee, overrides the scenario ("" = the scenario's)
};

/// `kairos run ...` or `kairos sweep ...` -> the options, or the exit code main() returns at once:
/// 0 after --help (help on `out`), kExitUsage after a bad command line (the
/// message on `err`). opt.plot is set; opt.progress is left to the caller.
std::variant<Cli, int> parse_args(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

/// The flags that depend on the run's agent count (--domain, --only,
/// --fault) applied to c.dist; "" or the one-line error (without "kairos: ").
std::string apply_run_flags(Cli& c, std::size_t agents);

/// --only SPEC (sim,sim=S,planner,agents,agents=A-B) into d for a run of n agents (d.sims set); "" or the error.
std::string parse_only(const std::string& spec, std::size_t n_agents, DistributedOptions& d);

}  // namespace kairos::launch
