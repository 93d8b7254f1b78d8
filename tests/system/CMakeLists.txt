# System tests: the real processes (kairos-sim, kairos-planner, kairos-agent)
# started directly, each under a timeout, each test on its own DDS domain
# (kairos_reserve_domains: one id per test case, the binary gets the first as
# KAIROS_TEST_DOMAIN_BASE) so that tests run in parallel. Label: system.
kairos_timeout(_timeout_180 180)
kairos_timeout(_timeout_300 300)
if(NOT TARGET kairos-sim OR NOT TARGET kairos-agent OR NOT TARGET kairos-planner OR NOT TARGET kairos)
  return()
endif()
set(_procs kairos-sim kairos-agent kairos-planner kairos)
kairos_process_test(test_system_distributed SOURCES test_distributed.cpp DOMAINS 12 LABELS system TIMEOUT 180
                    BINS ${_procs} kairos-dds-probe FILTER "-SystemRealtime.*")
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
kairos_process_test(test_system_launcher SOURCES test_launcher.cpp DOMAINS 12 LABELS system TIMEOUT 300 BINS kairos
                    DEPENDS ${_procs} FILTER "-LauncherRealtime.*")
# retry: as SystemRealtime above (scheduler timing of a real-time run).
set(_rt LauncherRealtime.CatchOnEachVendorArrivesWithin1cmAndReportsCommandAges)
add_test(NAME ${_rt} COMMAND test_system_launcher --gtest_filter=${_rt})
set_tests_properties(${_rt} PROPERTIES LABELS "system;retry" TIMEOUT ${_timeout_300} DISABLED ${_rt_disabled})

# --controller lee over DDS (lockstep, Cyclone by default): equals the in-process Lee run.
kairos_process_test(test_system_controller_lee SOURCES test_controller_lee.cpp DOMAINS 1 LABELS system TIMEOUT 300
                    BINS kairos DEPENDS ${_procs})

# The sharded sim: kairos run --sims 2 equals --sims 1 (Cyclone and Fast DDS), the multi-host
# procedure (--only sim=S, kairos merge-shards) equals the in-process run, bad shard specs.
kairos_process_test(test_system_shard SOURCES test_shard.cpp DOMAINS 5 LABELS system TIMEOUT 600 BINS kairos kairos-sim
                    DEPENDS ${_procs})

# Static discovery (kairos run --discovery peers): probes over fixed indices, the lockstep catch
# per vendor and mixed against the in-process run, bad settings, unanswered peers.
kairos_process_test(test_system_discovery SOURCES test_discovery.cpp DOMAINS 7 LABELS system TIMEOUT 300
                    BINS kairos kairos-dds-probe DEPENDS ${_procs})
# The running catch over DDS (issue #16): catch-drift (N = 2 and N = 8) and
# catch-loss in lockstep on each vendor, each equal to its in-process run.
kairos_process_test(test_system_replan SOURCES test_replan.cpp DOMAINS 6 LABELS system TIMEOUT 600 BINS kairos
                    DEPENDS ${_procs})
# --transport shm: each vendor's lockstep run over shared memory equals the
# in-process run and keeps its states and commands off UDP (own network
# namespace: root); after a kill -9 of every process nothing is left in
# /dev/shm or running. One RouDi per host (iceoryx 2.0), stopped by the kill
# test: one at a time (RESOURCE_LOCK).
kairos_process_test(test_system_shm SOURCES test_shm.cpp DOMAINS 3 LABELS system TIMEOUT 300 BINS kairos
                    DEPENDS ${_procs} PROPERTIES RESOURCE_LOCK iceoryx)
