# The sharded sim's pure parts (sim/node/src/shard.cpp, compiled in: the
# node library itself links the middleware) and record::min_pairwise_distance.
add_executable(test_shard ${CMAKE_CURRENT_LIST_DIR}/test_shard.cpp ${PROJECT_SOURCE_DIR}/sim/node/src/shard.cpp)
target_include_directories(test_shard PRIVATE ${PROJECT_SOURCE_DIR}/sim/node/src)
target_link_libraries(test_shard PRIVATE kairos_wire kairos_world kairos_record kairos_scenario_sim kairos_dds_api GTest::gtest_main)
target_compile_definitions(test_shard PRIVATE KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
kairos_warnings(test_shard)
gtest_discover_tests(test_shard TEST_PREFIX unit. PROPERTIES LABELS unit)
