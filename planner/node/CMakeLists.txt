# kairos-planner: plans from the sim's true initial states, publishes one Plan
# per vehicle (transient local) and watches the arrival at t_b.
add_library(kairos_planner_node STATIC src/planner_node.cpp src/fix_queue.cpp)
target_include_directories(kairos_planner_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kairos_planner_node PUBLIC kairos_scenario_core kairos_plan kairos_wire kairos_node_common kairos_dds
  PRIVATE nlohmann_json::nlohmann_json)
kairos_warnings(kairos_planner_node)

add_executable(kairos-planner src/main.cpp)
target_link_libraries(kairos-planner PRIVATE kairos_planner_node)
kairos_warnings(kairos-planner)
