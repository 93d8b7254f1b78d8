# Run recording (CSV + metrics). Does file I/O, so it is not part of the pure
# libraries; used by the in-process runner and by kairos-sim.
add_library(kairos_record STATIC src/recorder.cpp src/metrics_json.cpp)
target_include_directories(kairos_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_record PUBLIC kairos_plan kairos_core PRIVATE nlohmann_json::nlohmann_json)
kairos_warnings(kairos_record)
