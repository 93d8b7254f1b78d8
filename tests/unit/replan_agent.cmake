# agent::Pilot::replan (issue #16): plan revisions adopted without a jump, on
# the in-process plant (sim/dynamics). Included from tests/unit/CMakeLists.txt.
add_executable(test_pilot_replan ${CMAKE_CURRENT_LIST_DIR}/test_pilot_replan.cpp)
target_link_libraries(test_pilot_replan PRIVATE GTest::gtest_main kairos_pilot kairos_dynamics kairos_plan)
kairos_warnings(test_pilot_replan)
gtest_discover_tests(test_pilot_replan PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
