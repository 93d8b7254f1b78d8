// The sim's view of a scenario file (see core.hpp): the core sections plus
// the plant (airframe, disturbance, noise). Never the controller section:
// kairos-sim links no controller code.
#pragma once

#include "kairos/dynamics/airframe.hpp"
#include "kairos/dynamics/sensor_noise.hpp"
#include "kairos/scenario/core.hpp"
#include "kairos/world/world.hpp"

namespace kairos::scenario {

struct SimScenario : Core {
  // plant (the controller never sees these)
  dynamics::AirframeParams airframe;
  dynamics::DisturbanceParams disturbance;
  dynamics::NoiseParams noise;
};

/// Loads and validates the sim's sections of a scenario file. Throws ScenarioError.
SimScenario load_sim(const std::string& path);
SimScenario parse_sim(const std::string& yaml_text, const std::string& name);

/// The sim's world for n vehicles.
world::WorldConfig world_config(const SimScenario& s, const std::vector<core::VehicleState>& initial, std::uint64_t seed);

}  // namespace kairos::scenario
