# DDS Security end to end (label security): kairos security init, secure
# lockstep catches on each vendor, participants without or with the wrong
# rights, bad files. Each test is one lockstep catch or less.
add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(test_security PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_security_domains 15)
target_compile_definitions(test_security PRIVATE
  KAIROS_TEST_DOMAIN_BASE=${_security_domains}
  KAIROS_BIN="$<TARGET_FILE:kairos>"
  KAIROS_AGENT_BIN="$<TARGET_FILE:kairos-agent>"
  KAIROS_PROBE_BIN="$<TARGET_FILE:kairos-dds-probe>"
  KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_security kairos kairos-sim kairos-agent kairos-planner kairos-dds-probe)
kairos_warnings(test_security)
gtest_discover_tests(test_security PROPERTIES LABELS security TIMEOUT 300)
