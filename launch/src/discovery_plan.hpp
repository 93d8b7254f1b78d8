// How `kairos run` has its processes discover each other (--discovery,
// --peers): multicast SPDP, or static peers (kairos/dds/discovery.hpp) with a
// participant index per process that every host derives alike from --sims M
// and --agents N:
//   sim shard S: S    planner: M    recorder: M + 1    agent i: M + 2 + i
// The sims, the planner and the recorder announce themselves to every index
// on every peer host; an agent only to those M + 2, so agents never discover
// each other (bench/FINDINGS.md "Fast discovery").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace kairos::launch {

struct DiscoveryPlan {
  bool peers = false;               ///< false: multicast
  std::string why;                  ///< one phrase: why auto chose this
  std::vector<std::string> hosts;   ///< peers: IPv4 addresses of the run's hosts
  std::size_t sims = 1, agents = 0;
};

struct DiscoveryRequest {
  std::string mode = "auto";  ///< --discovery auto|multicast|peers
  std::string hosts;          ///< --peers A,B,... ("" = 127.0.0.1)
  std::size_t sims = 1, agents = 0;
  int domain = 0;
  bool multi_host = false;    ///< --only given
  bool secure = false;        ///< --secure given
  bool domain_given = false;  ///< --domain given (else a fresh one of this run's own)
};

/// The run's choice, or "" replaced by a one-line error (bad usage, exit 3)
/// in *error. auto: peers for a run on this host on a fresh domain of its own
/// (or with --peers) when the indices fit the domain's ports; multicast with
/// --domain and no --peers (tools such as kairos-record or kairos-foxglove
/// may join that domain, and they find a run by multicast only; a fixed
/// index could also collide with theirs), with --secure (not measured), with
/// CYCLONEDDS_URI or a Fast DDS XML profile (the user's configuration
/// rules), or with --only and no --peers (the other hosts unknown).
DiscoveryPlan plan_discovery(const DiscoveryRequest& r, std::string* error);

/// The environment entries of one child: KAIROS_DISCOVERY_INDEX/_PEERS in
/// peers mode, none for multicast. index: the child's participant index;
/// infrastructure: a sim, the planner or the recorder (announces to all).
std::vector<std::string> discovery_env(const DiscoveryPlan& p, std::size_t index, bool infrastructure);

std::size_t sim_participant_index(const DiscoveryPlan& p, std::size_t shard);
std::size_t planner_participant_index(const DiscoveryPlan& p);
std::size_t recorder_participant_index(const DiscoveryPlan& p);
std::size_t agent_participant_index(const DiscoveryPlan& p, std::size_t id);

}  // namespace kairos::launch
