# The agent's delay predictor (agent/node) against the plant's rigid body.
add_executable(test_delay_predictor ${CMAKE_CURRENT_LIST_DIR}/test_delay_predictor.cpp)
target_link_libraries(test_delay_predictor PRIVATE kairos_agent_node kairos_dynamics GTest::gtest_main)
kairos_warnings(test_delay_predictor)
gtest_discover_tests(test_delay_predictor PROPERTIES LABELS unit)
