# kairos-planner's queue of target fixes (what it takes from the wire).
# Included from tests/unit/CMakeLists.txt.
add_executable(test_fix_queue ${CMAKE_CURRENT_LIST_DIR}/test_fix_queue.cpp)
target_link_libraries(test_fix_queue PRIVATE GTest::gtest_main kairos_planner_node)
kairos_warnings(test_fix_queue)
gtest_discover_tests(test_fix_queue PROPERTIES LABELS unit)
