# The command line, parsed without exiting or printing to the terminal: shared
# by the launcher and the fuzz target fuzz_cli.
add_subdirectory(sweep)
add_library(kairos_launch_cli STATIC src/cli.cpp src/sweep_cli.cpp)
target_include_directories(kairos_launch_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kairos_launch_cli PUBLIC kairos_scenario kairos_sweep kairos_node_common CLI11::CLI11)
kairos_warnings(kairos_launch_cli)

# RouDi's lifecycle and the /dev/shm cleanup of --transport shm (shm.hpp):
# the launcher and kairos-bench.
add_library(kairos_shm STATIC src/shm.cpp)
target_include_directories(kairos_shm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kairos_shm PUBLIC kairos_dds kairos_node_common)
kairos_warnings(kairos_shm)

add_executable(kairos src/main.cpp src/inprocess.cpp src/replan_inprocess.cpp src/distributed.cpp src/shards.cpp
  src/supervisor.cpp src/record_child.cpp src/discovery_plan.cpp src/sweep_cmd.cpp src/replay_player.cpp)
target_link_libraries(kairos PRIVATE kairos_shm kairos_launch_cli kairos_sweep kairos_scenario kairos_pilot kairos_world kairos_record kairos_dds kairos_node_common kairos_mcap kairos_wire
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
kairos_warnings(kairos)
# `kairos run` starts these from its own directory.
foreach(t kairos-sim kairos-planner kairos-agent kairos-record)
  if(TARGET ${t})
    add_dependencies(kairos ${t})
  endif()
endforeach()
