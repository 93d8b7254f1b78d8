add_executable(kairos src/main.cpp src/inprocess.cpp src/distributed.cpp src/supervisor.cpp)
target_link_libraries(kairos PRIVATE kairos_scenario kairos_pilot kairos_world kairos_record kairos_dds kairos_node_common kairos_mcap kairos_wire
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(kairos PRIVATE KAIROS_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
kairos_warnings(kairos)
# `kairos run` starts these from its own directory.
foreach(t kairos-sim kairos-planner kairos-agent)
  if(TARGET ${t})
    add_dependencies(kairos ${t})
  endif()
endforeach()
