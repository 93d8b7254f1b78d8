# Scenario files: YAML -> validated structs. File I/O, so not a pure library.
# One library per process view (include/kairos/scenario/core.hpp), so that each
# executable links only the code of its own sections:
#   kairos_scenario_core   sim, mission, vehicles, spawn, success (plan, record)  kairos-planner
#   kairos_scenario_sim    + airframe, disturbance, noise         (world)         kairos-sim
#   kairos_scenario_agent  + controller                           (control)       kairos-agent
#   kairos_scenario        the whole file                         (all)           kairos (in process)
# tests/boundaries checks that kairos-agent holds no plant code and kairos-sim
# no controller code.
add_library(kairos_scenario_core STATIC src/core.cpp src/yaml_section.cpp)
target_include_directories(kairos_scenario_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_scenario_core PUBLIC kairos_plan kairos_record kairos_core PRIVATE yaml-cpp)
kairos_warnings(kairos_scenario_core)

add_library(kairos_scenario_sim STATIC src/sim.cpp)
target_link_libraries(kairos_scenario_sim PUBLIC kairos_scenario_core kairos_world PRIVATE yaml-cpp)
kairos_warnings(kairos_scenario_sim)

add_library(kairos_scenario_agent STATIC src/agent.cpp)
target_link_libraries(kairos_scenario_agent PUBLIC kairos_scenario_core kairos_control PRIVATE yaml-cpp)
kairos_warnings(kairos_scenario_agent)

add_library(kairos_scenario STATIC src/scenario.cpp)
target_link_libraries(kairos_scenario PUBLIC kairos_scenario_sim kairos_scenario_agent PRIVATE yaml-cpp)
kairos_warnings(kairos_scenario)
