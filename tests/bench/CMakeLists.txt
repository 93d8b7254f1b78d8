# Label bench: what depends on the speed of the machine.
#
# The controller's per-update cost, a wall-clock figure (it was in the unit
# label, where a loaded machine made a unit test fail). Label timing: a
# wall-clock target, so `./kairos test` leaves it out (ctest -L timing).
add_executable(test_controller_cost ${CMAKE_CURRENT_SOURCE_DIR}/test_controller_cost.cpp)
target_link_libraries(test_controller_cost PRIVATE GTest::gtest_main kairos_control kairos_dynamics)
kairos_warnings(test_controller_cost)
gtest_discover_tests(test_controller_cost PROPERTIES LABELS "bench;timing")

# Smoke runs of kairos-bench (a few seconds each): they check that every
# benchmark runs, its runs meet their flight criteria, and it writes valid
# JSON with the required keys; no timing assertions (the figures belong to
# `kairos-bench` runs on a quiet machine). Each gets its own DDS domain ids
# (--domain-base/--domain-count from kairos_reserve_domains).
# bench/ is added after tests/ by the root CMakeLists: its targets are
# resolved at generate time ($<TARGET_FILE:...>).
if(NOT KAIROS_BUILD_BENCH OR NOT TARGET kairos-sim OR NOT TARGET kairos-agent OR NOT TARGET kairos-planner OR NOT TARGET kairos)
  return()
endif()
find_program(KAIROS_PYTHON3 NAMES python3 REQUIRED)
set(_py ${KAIROS_PYTHON3})
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.py)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/out)
set(_vendors)
if(TARGET kairos_cyclone_types)
  list(APPEND _vendors cyclone)
endif()
if(TARGET kairos_fastdds_types)
  list(APPEND _vendors fastdds)
endif()
foreach(v ${_vendors})
  # latency: per round one kairos and one raw run, then ddsperf (5 runs).
  kairos_reserve_domains(_d 5)
  add_test(NAME bench.latency.${v}
    COMMAND ${_py} ${_check} $<TARGET_FILE:kairos-bench> ${_out}/latency-${v} latency
            --dds ${v} --samples 300 --rounds 2 --warmup 50 --ddsperf-s 2 --timeout-s 60
            --domain-base ${_d} --domain-count 5)
  kairos_reserve_domains(_d 2)
  add_test(NAME bench.scale.${v}
    COMMAND ${_py} ${_check} $<TARGET_FILE:kairos-bench> ${_out}/scale-${v} scale
            --dds ${v} --agents 1,2 --mode lockstep --point-timeout-s 120 --domain-base ${_d} --domain-count 2)
  set_tests_properties(bench.latency.${v} bench.scale.${v} PROPERTIES LABELS bench TIMEOUT 300)
endforeach()
# The bare prototype beside kairos in real time (--raw), one short point.
if(TARGET kairos_cyclone_types)
  kairos_reserve_domains(_d 2)
  add_test(NAME bench.scale_realtime_raw.cyclone
    COMMAND ${_py} ${_check} $<TARGET_FILE:kairos-bench> ${_out}/scale-realtime-raw-cyclone scale
            --dds cyclone --agents 1 --mode realtime --raw --point-timeout-s 120 --domain-base ${_d} --domain-count 2
            --scenario ${PROJECT_SOURCE_DIR}/tests/distributed/catch-short.yaml)
  set_tests_properties(bench.scale_realtime_raw.cyclone PROPERTIES LABELS bench TIMEOUT 300)
endif()

# kairos-bench scale --security (issue 13): one short N = 1 point plain and
# one with SIGN on Cyclone; checks that the SIGN point ran `kairos run
# --secure` with a PKI declaring SIGN and has a finite real-time factor and
# its ratio to the plain point (no timing assertion).
if(TARGET kairos_cyclone_types)
  kairos_reserve_domains(_d 2)
  add_test(NAME bench.scale_security.cyclone
    COMMAND ${_py} ${_check} $<TARGET_FILE:kairos-bench> ${_out}/scale-security-cyclone scale
            --dds cyclone --agents 1 --mode lockstep --security off,sign --point-timeout-s 120
            --domain-base ${_d} --domain-count 2 --scenario ${PROJECT_SOURCE_DIR}/tests/distributed/catch-short.yaml)
  set_tests_properties(bench.scale_security.cyclone PROPERTIES LABELS "bench;security" TIMEOUT 300)
endif()

# The latency-tolerance study, two short points (catch-short.yaml: t_b = 2 s,
# 3 s in all) on Cyclone: needs root for the network namespaces (skips
# otherwise). Serial: a real-time run shares the CPU with nothing else.
if(TARGET kairos-netem AND TARGET kairos_cyclone_types)
  add_test(NAME bench.network.cyclone
    COMMAND ${_py} ${_check} $<TARGET_FILE:kairos-bench> ${_out}/network-cyclone network
            --dds cyclone --delays-ms 0,2 --loss-pct 1 --refine 0
            --scenario ${PROJECT_SOURCE_DIR}/tests/distributed/catch-short.yaml)
  set_tests_properties(bench.network.cyclone PROPERTIES LABELS "bench;distributed" TIMEOUT 300
    SKIP_RETURN_CODE 77 RUN_SERIAL TRUE RESOURCE_LOCK kairos_netns FIXTURES_REQUIRED kairos_netns)
endif()
