// A whole scenario file (see core.hpp): what the in-process runner, which is
// plant and controller in one process, reads. Every section is checked.
#pragma once

#include "kairos/control/vehicle_controller.hpp"
#include "kairos/scenario/sim.hpp"

namespace kairos::scenario {

struct Scenario : SimScenario {
  control::ControllerConfig controller;  ///< the controller section (agent.hpp)
};

/// Loads and validates a scenario file. Throws ScenarioError.
Scenario load(const std::string& path);
/// Same, from YAML text (the name is used in messages).
Scenario parse(const std::string& yaml_text, const std::string& name);

}  // namespace kairos::scenario
