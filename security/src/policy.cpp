// Least privilege per process, from the topic declarations (topics.hpp).
#include <string>

#include "kairos/dds/topics.hpp"
#include "kairos/security/security.hpp"

namespace kairos::security {

namespace topics = dds::topics;

std::string sim_identity() { return "sim"; }
std::string planner_identity() { return "planner"; }
std::string agent_identity(std::size_t id) { return "agent-" + std::to_string(id); }
std::string monitor_identity() { return "monitor"; }

Grant grant_for(const std::string& identity, std::size_t agents) {
  Grant g{identity, {}, {}};
  if (identity == sim_identity()) {
    // kairos-sim: states out, commands and status in, the plans it records.
    g.publish.push_back(topics::kSwarm.name);
    g.publish.push_back(topics::kTarget.name);
    for (std::size_t i = 0; i < agents; ++i) g.publish.push_back(topics::vehicle_state(i).name);
    for (std::size_t i = 0; i < agents; ++i) g.subscribe.push_back(topics::vehicle_command(i).name);
    g.subscribe.push_back(topics::kStatus.name);
    g.subscribe.push_back(topics::kPlan.name);
  } else if (identity == planner_identity()) {
    // kairos-planner: plans from the sim's step-0 swarm states.
    g.publish.push_back(topics::kPlan.name);
    g.subscribe.push_back(topics::kSwarm.name);
    g.subscribe.push_back(topics::kTarget.name);
  } else if (identity == monitor_identity()) {
    g.subscribe.push_back("kairos/*");  // every topic of topics.hpp
  } else if (identity.rfind("agent-", 0) == 0 && identity.size() > 6 &&
             identity.find_first_not_of("0123456789", 6) == std::string::npos) {
    // kairos-agent i: its own command and its status out; its own state and the plan in.
    const auto id = static_cast<std::uint32_t>(std::stoul(identity.substr(6)));
    g.publish.push_back(topics::vehicle_command(id).name);
    g.publish.push_back(topics::kStatus.name);
    g.subscribe.push_back(topics::vehicle_state(id).name);
    g.subscribe.push_back(topics::kPlan.name);
  } else {
    throw ConfigError("unknown security identity '" + identity + "' (use sim, planner, agent-<i> or monitor)");
  }
  return g;
}

}  // namespace kairos::security
