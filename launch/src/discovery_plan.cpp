#include "discovery_plan.hpp"

#include <cstdlib>

#include "kairos/dds/dds.hpp"
#include "kairos/dds/discovery.hpp"

namespace kairos::launch {

namespace {

bool env_set(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0';
}

// The vendor configuration that kairos leaves to the user when it is set.
const char* user_config_env() {
  for (const char* n : {"CYCLONEDDS_URI", "FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE"})
    if (env_set(n)) return n;
  return nullptr;
}

}  // namespace

DiscoveryPlan plan_discovery(const DiscoveryRequest& r, std::string* error) {
  error->clear();
  DiscoveryPlan p;
  p.sims = r.sims;
  p.agents = r.agents;
  if (r.mode != "auto" && r.mode != "multicast" && r.mode != "peers") {
    *error = "--discovery '" + r.mode + "' is not auto, multicast or peers";
    return p;
  }
  if (!r.hosts.empty()) {
    if (r.mode == "multicast") {
      *error = "--peers lists hosts for --discovery peers; drop it or use --discovery peers";
      return p;
    }
    // Reuse the DDS layer's address check: every host as participant 0.
    std::string probe;
    std::string item;
    for (char c : r.hosts + ",") {
      if (c != ',') {
        item += c;
        continue;
      }
      if (!item.empty()) {
        try {
          dds::parse_discovery_peers("0@" + item);
        } catch (const dds::Error&) {
          *error = "--peers: '" + item + "' is not an IPv4 address (list the run's hosts, e.g. --peers 10.0.0.1,10.0.0.2)";
          return p;
        }
        p.hosts.push_back(item);
      }
      item.clear();
    }
    if (p.hosts.empty()) {
      *error = "--peers: no address given (list the run's hosts, e.g. --peers 10.0.0.1,10.0.0.2)";
      return p;
    }
  } else {
    p.hosts = {"127.0.0.1"};
  }
  const std::size_t needed = r.sims + 2 + r.agents;  // indices 0..needed-1
  const std::size_t max_index = static_cast<std::size_t>(dds::max_participant_index(r.domain));
  if (r.mode == "multicast") {
    p.why = "--discovery multicast";
    return p;
  }
  if (r.mode == "peers") {
    if (const char* n = user_config_env()) {
      *error = std::string("--discovery peers: ") + n +
               " is set, and kairos then leaves discovery to that configuration; unset it or use --discovery multicast";
      return p;
    }
    if (needed - 1 > max_index) {
      *error = "--discovery peers: " + std::to_string(needed) + " participants need indices up to " +
               std::to_string(needed - 1) + ", domain " + std::to_string(r.domain) + " has ports for 0-" +
               std::to_string(max_index) + " (fewer agents, a lower --domain, or --discovery multicast)";
      return p;
    }
    p.peers = true;
    p.why = "--discovery peers";
    return p;
  }
  if (const char* n = user_config_env()) {
    p.why = std::string(n) + " is set";
  } else if (r.secure) {
    p.why = "--secure";
  } else if (r.multi_host && r.hosts.empty()) {
    p.why = "--only without --peers";
  } else if (r.domain_given && r.hosts.empty()) {
    p.why = "--domain without --peers: other tools may join it";
  } else if (needed - 1 > max_index) {
    p.why = std::to_string(needed) + " participants exceed the domain's " + std::to_string(max_index + 1) + " indices";
  } else {
    p.peers = true;
    p.why = "auto";
  }
  if (!p.peers) p.hosts.clear();
  return p;
}

std::size_t sim_participant_index(const DiscoveryPlan&, std::size_t shard) { return shard; }
std::size_t planner_participant_index(const DiscoveryPlan& p) { return p.sims; }
std::size_t recorder_participant_index(const DiscoveryPlan& p) { return p.sims + 1; }
std::size_t agent_participant_index(const DiscoveryPlan& p, std::size_t id) { return p.sims + 2 + id; }

std::vector<std::string> discovery_env(const DiscoveryPlan& p, std::size_t index, bool infrastructure) {
  if (!p.peers) return {};
  const std::size_t last = infrastructure ? p.sims + 2 + p.agents : p.sims + 2;  // announce to [0, last)
  std::vector<dds::DiscoveryPeer> peers;
  for (const std::string& h : p.hosts)
    for (std::size_t i = 0; i < last; ++i)
      if (!(i == index && h == "127.0.0.1")) peers.push_back({static_cast<int>(i), h});
  return {std::string(dds::kDiscoveryIndexEnv) + "=" + std::to_string(index),
          std::string(dds::kDiscoveryPeersEnv) + "=" + dds::format_discovery_peers(peers)};
}

}  // namespace kairos::launch
