# System tests: the real processes (kairos-sim, kairos-planner, kairos-agent)
# started directly, each under a timeout, each test on its own DDS domain
# (100..119; the launcher tests 150..169) so that tests run in parallel. Label: system.
if(NOT TARGET kairos-sim OR NOT TARGET kairos-agent OR NOT TARGET kairos-planner OR NOT TARGET kairos)
  return()
endif()
add_executable(test_system_distributed test_distributed.cpp)
target_link_libraries(test_system_distributed PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(test_system_distributed PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_system_distributed PRIVATE
  KAIROS_SIM_BIN="$<TARGET_FILE:kairos-sim>"
  KAIROS_AGENT_BIN="$<TARGET_FILE:kairos-agent>"
  KAIROS_PLANNER_BIN="$<TARGET_FILE:kairos-planner>"
  KAIROS_BIN="$<TARGET_FILE:kairos>"
  KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
if(TARGET kairos_dds_fastdds)
  target_compile_definitions(test_system_distributed PRIVATE KAIROS_TEST_FASTDDS=1)
endif()
if(TARGET kairos_dds_cyclone)
  target_compile_definitions(test_system_distributed PRIVATE KAIROS_TEST_CYCLONE=1)
endif()
add_dependencies(test_system_distributed kairos-sim kairos-agent kairos-planner kairos)
kairos_warnings(test_system_distributed)
gtest_discover_tests(test_system_distributed PROPERTIES LABELS system TIMEOUT 180)

# The same system through the `kairos run` launcher (domains 150..169).
add_executable(test_system_launcher test_launcher.cpp)
target_link_libraries(test_system_launcher PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_system_launcher PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_system_launcher PRIVATE KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_system_launcher kairos kairos-sim kairos-agent kairos-planner)
kairos_warnings(test_system_launcher)
gtest_discover_tests(test_system_launcher PROPERTIES LABELS system TIMEOUT 300)
