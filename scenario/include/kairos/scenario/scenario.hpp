// A whole scenario file (see core.hpp): what the in-process runner, which is
// plant and controller in one process, reads. Every section is checked.
#pragma once

#include "kairos/control/controller.hpp"
#include "kairos/scenario/sim.hpp"

namespace kairos::scenario {

struct Scenario : SimScenario {
  control::ControllerParams controller;  ///< model-free gains (agent.hpp's section)
};

/// Loads and validates a scenario file. Throws ScenarioError.
Scenario load(const std::string& path);
/// Same, from YAML text (the name is used in messages).
Scenario parse(const std::string& yaml_text, const std::string& name);

}  // namespace kairos::scenario
