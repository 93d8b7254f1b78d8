# Scenario files: YAML -> validated structs. File I/O, so not a pure library.
add_library(kairos_scenario STATIC src/scenario.cpp src/controller_yaml.cpp src/yaml_section.cpp)
target_include_directories(kairos_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_scenario PUBLIC kairos_control kairos_plan kairos_record kairos_world PRIVATE yaml-cpp)
kairos_warnings(kairos_scenario)
