// The agent's view of a scenario file (see core.hpp): the core sections plus
// the controller section (which controller, the SMC's gains, Lee's nominal
// airframe and gains). Never the plant sections: kairos-agent
// links no plant code.
#pragma once

#include "kairos/control/vehicle_controller.hpp"
#include "kairos/scenario/core.hpp"

namespace kairos::scenario {

struct AgentScenario : Core {
  control::ControllerConfig controller;  ///< type, the SMC's gains, Lee's belief and gains
};

/// Loads and validates the agent's sections of a scenario file. Throws ScenarioError.
AgentScenario load_agent(const std::string& path);
AgentScenario parse_agent(const std::string& yaml_text, const std::string& name);

}  // namespace kairos::scenario
