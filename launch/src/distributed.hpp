// The distributed run: kairos-sim, kairos-planner and N kairos-agent
// processes over DDS on one domain, supervised by the launcher.
#pragma once

#include <atomic>
#include <map>
#include <set>
#include <string>

#include "inprocess.hpp"
#include "kairos/dds/transport.hpp"

namespace kairos::launch {

struct DistributedOptions {
  std::string scenario_path;     ///< passed to every child (absolute)
  std::string mode = "lockstep";  ///< lockstep | realtime
  double rate = 1.0;             ///< realtime: sim seconds per wall second
  unsigned playout_steps = 0;    ///< --playout-steps, to the sim and every agent
  std::string dds;               ///< vendor for every process ("" = KAIROS_DDS or cyclone)
  std::string dds_sim, dds_planner, dds_agents;  ///< per-process overrides (mixed runs)
  int domain = -1;               ///< -1: a fresh one
  bool only_set = false;         ///< --only given: start just this host's share
  bool only_sim = true, only_planner = true;
  std::size_t sims = 1;          ///< --sims M: M sharded kairos-sim (shards.hpp)
  std::set<std::size_t> only_sims;  ///< --only sim=S: these shards (only_sim: every one)
  std::set<std::size_t> only_agents;  ///< with only_set
  std::map<std::size_t, std::string> faults;  ///< agent id -> --fault spec (test hook)
  double timeout_s = 0.0;        ///< 0: derived from the scenario
  /// --start-timeout-s: every child's bound on its start (kairos-sim and
  /// kairos-planner --start-timeout-s, kairos-agent --plan-timeout-s); 0:
  /// their own default. Secure Fast DDS authenticates every pair of
  /// participants, which takes longer than plain discovery on a loaded host.
  double start_timeout_s = 0.0;
  std::string controller;        ///< passed to every kairos-agent as --controller ("" = the scenario's)
  std::string secure_dir;        ///< --secure DIR (absolute): DDS Security for every process
  std::string discovery = "auto";  ///< --discovery auto|multicast|peers (discovery_plan.hpp)
  std::string peers;             ///< --peers A,B: the run's hosts for peers discovery ("" = this host)
  std::string transport;         ///< --transport udp|shm ("" = kDefaultTransport, falling back to udp)
};

/// What `kairos run` uses without --transport (bench/FINDINGS.md "Shared memory").
constexpr dds::Transport kDefaultTransport = dds::Transport::Udp;
inline const char* launch_transport_default_text() {
  return kDefaultTransport == dds::Transport::Shm ? "shm, else udp when RouDi cannot start" : "udp";
}

/// Parses "--only sim,planner,agents=0-3,agents=5" into the options; returns
/// an error message ("" when fine).
int run_distributed(const scenario::Scenario& s, const RunOptions& o, const DistributedOptions& d,
                    const std::atomic<bool>& stop);

/// One summary of a run directory's metrics.json on stdout (both modes).
void print_summary(const std::string& dir);

}  // namespace kairos::launch
