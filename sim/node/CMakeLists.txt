# kairos-sim: the plant process (World + Recorder behind DDS). Never links the
# controller (kairos_control / kairos_pilot): its scenario view is
# kairos_scenario_sim. tests/boundaries fails when controller code reaches
# the executable.
add_subdirectory(loss)
add_library(kairos_sim_node STATIC src/sim_node.cpp src/ack_pacer.cpp src/shard.cpp src/transport.cpp src/transport_stats.cpp)
target_include_directories(kairos_sim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kairos_sim_node PUBLIC kairos_world kairos_record kairos_scenario_sim kairos_wire kairos_node_common
  kairos_dds kairos_loss)
kairos_warnings(kairos_sim_node)

add_executable(kairos-sim src/main.cpp)
target_link_libraries(kairos-sim PRIVATE kairos_sim_node)
kairos_warnings(kairos-sim)
