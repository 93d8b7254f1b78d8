# Wire conversions (kairos_wire): exact, double for double.
add_executable(test_wire ${CMAKE_CURRENT_LIST_DIR}/test_wire.cpp)
target_link_libraries(test_wire PRIVATE kairos_wire kairos_dds_api kairos_scenario GTest::gtest_main)
target_compile_definitions(test_wire PRIVATE KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
kairos_warnings(test_wire)
gtest_discover_tests(test_wire PROPERTIES LABELS unit)

