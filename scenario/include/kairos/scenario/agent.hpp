// The agent's view of a scenario file (see core.hpp): the core sections plus
// the model-free controller's gains. Never the plant sections: kairos-agent
// links no plant code.
#pragma once

#include "kairos/control/controller.hpp"
#include "kairos/scenario/core.hpp"

namespace kairos::scenario {

struct AgentScenario : Core {
  control::ControllerParams controller;
};

/// Loads and validates the agent's sections of a scenario file. Throws ScenarioError.
AgentScenario load_agent(const std::string& path);
AgentScenario parse_agent(const std::string& yaml_text, const std::string& name);

}  // namespace kairos::scenario
