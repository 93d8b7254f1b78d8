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
# The secure catch over Fast DDS was in label retry: about one try in eight
# never started (a Fast DDS 2.9.1 race in matching the handshake endpoints,
# which secure Fast DDS participants now avoid by discovering over unicast
# only; bench/FINDINGS.md "Fast DDS secure start"). After that, 13 consecutive
# first-try passes at load 15-150 (2026-12-17); the one failure of that loop,
# before them, was not at the start: both agents silent for 2 s mid-flight
# while an 18-process secure start ran beside it.
gtest_discover_tests(test_security PROPERTIES LABELS security TIMEOUT 300)
