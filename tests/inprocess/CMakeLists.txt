# In-process scenario runs through the real `kairos` command line.
kairos_timeout(_timeout_300 300)
add_executable(test_inprocess_runs test_inprocess_runs.cpp)
target_link_libraries(test_inprocess_runs PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_inprocess_runs PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_inprocess_runs PRIVATE KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_inprocess_runs kairos)
kairos_warnings(test_inprocess_runs)
gtest_discover_tests(test_inprocess_runs PROPERTIES LABELS "inprocess" TIMEOUT ${_timeout_300})

# `kairos sweep` end to end (small sweeps), and its case runner against `kairos run`.
add_executable(test_sweep_runs test_sweep_runs.cpp)
target_link_libraries(test_sweep_runs PRIVATE GTest::gtest_main kairos_sweep nlohmann_json::nlohmann_json)
target_include_directories(test_sweep_runs PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_sweep_runs PRIVATE KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_sweep_runs kairos)
kairos_warnings(test_sweep_runs)
gtest_discover_tests(test_sweep_runs PROPERTIES LABELS "inprocess" TIMEOUT ${_timeout_300})
# The controller choice (--controller smc_tbg|lee) through the `kairos` command line.
add_executable(test_controllers test_controllers.cpp)
target_link_libraries(test_controllers PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_controllers PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_controllers PRIVATE KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_controllers kairos)
kairos_warnings(test_controllers)
gtest_discover_tests(test_controllers PROPERTIES LABELS "inprocess" TIMEOUT ${_timeout_300})
# The running catch (issue #16): drifting balloon and a lost vehicle, re-planned in process.
add_executable(test_replan_runs test_replan_runs.cpp)
target_link_libraries(test_replan_runs PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_replan_runs PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_replan_runs PRIVATE KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_replan_runs kairos)
kairos_warnings(test_replan_runs)
gtest_discover_tests(test_replan_runs PROPERTIES LABELS "inprocess" TIMEOUT ${_timeout_300})
# Late joiners (issue #16): catch-join.yaml, a join too late for the joiner's
# reach, and a sweep of the join time over its accepted range.
add_executable(test_join_runs test_join_runs.cpp)
target_link_libraries(test_join_runs PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_join_runs PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_join_runs PRIVATE KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_join_runs kairos)
kairos_warnings(test_join_runs)
gtest_discover_tests(test_join_runs PROPERTIES LABELS "inprocess" TIMEOUT ${_timeout_300})
