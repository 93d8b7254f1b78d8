# kairos-agent: one vehicle's controller process. Links the pilot (plan +
# model-free controller), the wire conversions and the DDS API; never the
# plant (kairos_dynamics / kairos_world): its scenario view is
# kairos_scenario_agent (controller section, dt, duration). tests/boundaries
# fails when plant code reaches the executable.
add_library(kairos_agent_node STATIC src/agent_node.cpp src/delay_predictor.cpp)
target_include_directories(kairos_agent_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kairos_agent_node PUBLIC kairos_pilot kairos_wire kairos_node_common kairos_dds)
kairos_warnings(kairos_agent_node)

add_executable(kairos-agent src/main.cpp)
target_link_libraries(kairos-agent PRIVATE kairos_agent_node kairos_scenario_agent)
kairos_warnings(kairos-agent)
