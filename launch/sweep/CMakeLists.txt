# The robustness sweep of `kairos sweep` (launch/src/sweep_cmd.cpp is its shell):
# sampling the cases, flying one, judging it, the sweep.json document. Pure:
# no threads, clocks or I/O (the Recorder is used without its CSV).
add_library(kairos_sweep STATIC src/sweep.cpp)
target_include_directories(kairos_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_sweep PUBLIC kairos_scenario kairos_pilot kairos_world kairos_record nlohmann_json::nlohmann_json)
kairos_warnings(kairos_sweep)
