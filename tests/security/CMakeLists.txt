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
set(_fastdds_secure_catches
    SecureLockstep.CatchOnFastDdsEqualsThePlainLockstepRunByteForByte)
list(JOIN _fastdds_secure_catches ":" _filter)
gtest_discover_tests(test_security TEST_FILTER "-${_filter}" PROPERTIES LABELS security TIMEOUT 300)
# retry: the secure catch over Fast DDS. In loops beside a loaded box (load
# 14-27 on 2 cores, 2026-12-17) every secure Fast DDS catch failed about one
# try in eight, whether or not another participant joined: some participants
# never finish their secure start within the 60 s start timeout ("agent(s)
# not ready: 1 (never seen); state/command topics of vehicle(s) 1 not
# matched", or the planner matching nobody), and once a participant joining
# mid-run cost agent 0 its liveliness. Fast DDS 2.9.1's secure discovery under
# CPU starvation; the Cyclone secure catches never failed (bench/FINDINGS.md
# "DDS Security"). The refusal cases, on both vendors, stay first-try.
foreach(_t IN LISTS _fastdds_secure_catches)
  add_test(NAME ${_t} COMMAND test_security --gtest_filter=${_t})
  set_tests_properties(${_t} PROPERTIES LABELS "security;retry" TIMEOUT 300)
endforeach()
