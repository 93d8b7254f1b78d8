# Static discovery's pure parts: the RTPS port arithmetic and peer lists
# (dds/src/discovery.cpp in kairos_dds_api) and the launcher's choice and
# per-child settings (launch/src/discovery_plan.cpp, compiled in).
add_executable(test_discovery_plan ${CMAKE_CURRENT_LIST_DIR}/test_discovery_plan.cpp ${PROJECT_SOURCE_DIR}/launch/src/discovery_plan.cpp)
target_include_directories(test_discovery_plan PRIVATE ${PROJECT_SOURCE_DIR}/launch/src)
target_link_libraries(test_discovery_plan PRIVATE kairos_dds_api GTest::gtest_main)
kairos_warnings(test_discovery_plan)
gtest_discover_tests(test_discovery_plan TEST_PREFIX unit. PROPERTIES LABELS unit)
