# System tests: the real processes (kairos-sim, kairos-planner, kairos-agent)
# started directly, each under a timeout, each test on its own DDS domain
# (kairos_reserve_domains: one id per test case, the binary gets the first as
# KAIROS_TEST_DOMAIN_BASE) so that tests run in parallel. Label: system.
kairos_timeout(_timeout_180 180)
kairos_timeout(_timeout_300 300)
kairos_timeout(_timeout_600 600)
if(NOT TARGET kairos-sim OR NOT TARGET kairos-agent OR NOT TARGET kairos-planner OR NOT TARGET kairos)
  return()
endif()
add_executable(test_system_distributed test_distributed.cpp)
target_link_libraries(test_system_distributed PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(test_system_distributed PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_system_domains 12)
target_compile_definitions(test_system_distributed PRIVATE
  KAIROS_TEST_DOMAIN_BASE=${_system_domains}
  KAIROS_SIM_BIN="$<TARGET_FILE:kairos-sim>"
  KAIROS_AGENT_BIN="$<TARGET_FILE:kairos-agent>"
  KAIROS_PLANNER_BIN="$<TARGET_FILE:kairos-planner>"
  KAIROS_BIN="$<TARGET_FILE:kairos>"
  KAIROS_PROBE_BIN="$<TARGET_FILE:kairos-dds-probe>"
  KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
if(TARGET kairos_dds_fastdds)
  target_compile_definitions(test_system_distributed PRIVATE KAIROS_TEST_FASTDDS=1)
endif()
if(TARGET kairos_dds_cyclone)
  target_compile_definitions(test_system_distributed PRIVATE KAIROS_TEST_CYCLONE=1)
endif()
add_dependencies(test_system_distributed kairos-sim kairos-agent kairos-planner kairos kairos-dds-probe)
kairos_warnings(test_system_distributed)
gtest_discover_tests(test_system_distributed TEST_FILTER "-SystemRealtime.*" PROPERTIES LABELS system TIMEOUT ${_timeout_180})
# retry: a real-time run meets its criteria only when the scheduler gives the
# sim and agents their 1 ms ticks; a loaded machine can starve them for tens
# of ms (a stale command held that long), which no test can prevent.
# Sanitizer builds (KAIROS_SANITIZE) register the two real-time tests below
# DISABLED, so ctest lists them as "Not Run (Disabled)": their catch criteria
# hold only when every 1 ms tick is met, and a sanitizer slows kairos code
# 2-15x, so they would measure the sanitizer, not the code. The real-time loop
# still runs sanitized in Launcher.CtrlCStopsEveryChildWithinTwoSecondsAndKeepsTheData.
if(KAIROS_SANITIZE)
  set(_rt_disabled TRUE)
else()
  set(_rt_disabled FALSE)
endif()
if(TARGET kairos_dds_cyclone)  # the test is compiled with KAIROS_TEST_CYCLONE only
  add_test(NAME SystemRealtime.CatchAtTwiceRealTime
           COMMAND test_system_distributed --gtest_filter=SystemRealtime.CatchAtTwiceRealTime)
  set_tests_properties(SystemRealtime.CatchAtTwiceRealTime PROPERTIES LABELS "system;retry" TIMEOUT ${_timeout_180} DISABLED ${_rt_disabled})
endif()

# The same system through the `kairos run` launcher.
add_executable(test_system_launcher test_launcher.cpp)
target_link_libraries(test_system_launcher PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_system_launcher PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_launcher_domains 12)
target_compile_definitions(test_system_launcher PRIVATE KAIROS_TEST_DOMAIN_BASE=${_launcher_domains} KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_system_launcher kairos kairos-sim kairos-agent kairos-planner)
kairos_warnings(test_system_launcher)
gtest_discover_tests(test_system_launcher TEST_FILTER "-LauncherRealtime.*" PROPERTIES LABELS system TIMEOUT ${_timeout_300})
# retry: as SystemRealtime above (scheduler timing of a real-time run).
set(_rt LauncherRealtime.CatchOnEachVendorArrivesWithin1cmAndReportsCommandAges)
add_test(NAME ${_rt} COMMAND test_system_launcher --gtest_filter=${_rt})
set_tests_properties(${_rt} PROPERTIES LABELS "system;retry" TIMEOUT ${_timeout_300} DISABLED ${_rt_disabled})

# --controller lee over DDS (lockstep, Cyclone by default): equals the in-process Lee run.
add_executable(test_system_controller_lee test_controller_lee.cpp)
target_link_libraries(test_system_controller_lee PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_system_controller_lee PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_lee_domain 1)
target_compile_definitions(test_system_controller_lee PRIVATE KAIROS_TEST_DOMAIN_BASE=${_lee_domain} KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_system_controller_lee kairos kairos-sim kairos-agent kairos-planner)
kairos_warnings(test_system_controller_lee)
gtest_discover_tests(test_system_controller_lee PROPERTIES LABELS system TIMEOUT ${_timeout_300})

# The sharded sim: kairos run --sims 2 equals --sims 1 (Cyclone and Fast DDS), the multi-host
# procedure (--only sim=S, kairos merge-shards) equals the in-process run, bad shard specs.
add_executable(test_system_shard test_shard.cpp)
target_link_libraries(test_system_shard PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_system_shard PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_shard_domains 5)
target_compile_definitions(test_system_shard PRIVATE KAIROS_TEST_DOMAIN_BASE=${_shard_domains} KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SIM_BIN="$<TARGET_FILE:kairos-sim>" KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
if(TARGET kairos_dds_fastdds)
  target_compile_definitions(test_system_shard PRIVATE KAIROS_TEST_FASTDDS=1)
endif()
add_dependencies(test_system_shard kairos kairos-sim kairos-agent kairos-planner)
kairos_warnings(test_system_shard)
gtest_discover_tests(test_system_shard PROPERTIES LABELS system TIMEOUT ${_timeout_600})

# Static discovery (kairos run --discovery peers): probes over fixed indices, the lockstep catch
# per vendor and mixed against the in-process run, bad settings, unanswered peers.
add_executable(test_system_discovery test_discovery.cpp)
target_link_libraries(test_system_discovery PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(test_system_discovery PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_discovery_domains 7)
target_compile_definitions(test_system_discovery PRIVATE KAIROS_TEST_DOMAIN_BASE=${_discovery_domains} KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_PROBE_BIN="$<TARGET_FILE:kairos-dds-probe>" KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
foreach(_v cyclone fastdds)
  if(TARGET kairos_dds_${_v})
    string(TOUPPER ${_v} _V)
    target_compile_definitions(test_system_discovery PRIVATE KAIROS_TEST_${_V}=1)
  endif()
endforeach()
add_dependencies(test_system_discovery kairos kairos-sim kairos-agent kairos-planner kairos-dds-probe)
kairos_warnings(test_system_discovery)
gtest_discover_tests(test_system_discovery PROPERTIES LABELS system TIMEOUT ${_timeout_300})
# The running catch over DDS (issue #16): catch-drift (N = 2 on both vendors,
# N = 8 on Cyclone) and catch-loss in lockstep, each equal to its in-process run.
add_executable(test_system_replan test_replan.cpp)
target_link_libraries(test_system_replan PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_system_replan PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_replan_domains 5)
target_compile_definitions(test_system_replan PRIVATE KAIROS_TEST_DOMAIN_BASE=${_replan_domains} KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
if(TARGET kairos_dds_fastdds)
  target_compile_definitions(test_system_replan PRIVATE KAIROS_TEST_FASTDDS=1)
endif()
if(TARGET kairos_dds_cyclone)
  target_compile_definitions(test_system_replan PRIVATE KAIROS_TEST_CYCLONE=1)
endif()
add_dependencies(test_system_replan kairos kairos-sim kairos-agent kairos-planner)
kairos_warnings(test_system_replan)
gtest_discover_tests(test_system_replan PROPERTIES LABELS system TIMEOUT ${_timeout_600})
# --transport shm: each vendor's lockstep run over shared memory equals the
# in-process run and keeps its states and commands off UDP (own network
# namespace: root); after a kill -9 of every process nothing is left in
# /dev/shm or running. One RouDi per host (iceoryx 2.0), stopped by the kill
# test: one at a time (RESOURCE_LOCK).
add_executable(test_system_shm test_shm.cpp)
target_link_libraries(test_system_shm PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_system_shm PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
kairos_reserve_domains(_shm_domains 3)
target_compile_definitions(test_system_shm PRIVATE KAIROS_TEST_DOMAIN_BASE=${_shm_domains} KAIROS_BIN="$<TARGET_FILE:kairos>"
                           KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(test_system_shm kairos kairos-sim kairos-agent kairos-planner)
kairos_warnings(test_system_shm)
gtest_discover_tests(test_system_shm PROPERTIES LABELS system TIMEOUT ${_timeout_300} RESOURCE_LOCK iceoryx)
