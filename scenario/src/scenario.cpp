// The whole file (scenario.hpp): the core sections, the sim's and the agent's.
#include "kairos/scenario/scenario.hpp"

#include "yaml_section.hpp"

namespace kairos::scenario {

Scenario parse(const std::string& text, const std::string& name) {
  Scenario s;
  detail::parse_document(text, name, s, [&](detail::Section& top) {
    detail::parse_sim_sections(top, s);
    detail::parse_controller_section(top, s.controller);
    // The controller's safety envelope caps the thrust as the airframe's limits do.
    if (s.controller.type == control::ControllerType::kLee)
      detail::check_replan_envelope(s, s.controller.lee.thrust_max_n, "controller.lee.thrust_max_n");
    else
      detail::check_replan_envelope(s, s.controller.smc.position.u_max_n, "controller.position.u_max_n");
  });
  return s;
}

Scenario load(const std::string& path) { return parse(detail::read_file(path), path); }

}  // namespace kairos::scenario
