# Distributed tests in Linux network namespaces (label: distributed).
# run.sh builds its own namespaces (kairos-<pid>-hub/-sim/-planner/-a0/-a1),
# veth pairs, a bridge inside the hub namespace and, for impairment,
# kairos-netem relays; it removes all of it on exit (also on failure or
# interruption). Without root or `ip netns` each test SKIPs (exit 77).
# The tests share one RESOURCE_LOCK (CPU-bound lockstep timing; they could
# run in parallel network-wise, every run has its own namespaces).
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux" OR NOT TARGET kairos-netem)
  return()
endif()
find_program(KAIROS_BASH bash)
if(NOT KAIROS_BASH)
  return()
endif()

set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
set(_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)

function(kairos_dist_test name timeout)
  add_test(NAME distributed.${name}
           COMMAND ${KAIROS_BASH} ${_run} --bin ${_bin} --src ${PROJECT_SOURCE_DIR} ${ARGN})
  set_tests_properties(distributed.${name} PROPERTIES
    LABELS distributed
    SKIP_RETURN_CODE 77
    TIMEOUT ${timeout}
    RESOURCE_LOCK kairos_netns
    FIXTURES_REQUIRED kairos_netns
    ENVIRONMENT "KN_WORK=${_work}")
endfunction()

# Fixture: stale namespaces of crashed runs removed first; at the end (pass or
# fail) nothing of ours may be left.
add_test(NAME distributed.setup COMMAND ${KAIROS_BASH} ${_run} --bin ${_bin} --src ${PROJECT_SOURCE_DIR} setup)
set_tests_properties(distributed.setup PROPERTIES LABELS distributed SKIP_RETURN_CODE 77 TIMEOUT 60
  FIXTURES_SETUP kairos_netns)
add_test(NAME distributed.cleanup_check COMMAND ${KAIROS_BASH} ${_run} --bin ${_bin} --src ${PROJECT_SOURCE_DIR} check-clean)
set_tests_properties(distributed.cleanup_check PROPERTIES LABELS distributed SKIP_RETURN_CODE 77 TIMEOUT 60
  FIXTURES_CLEANUP kairos_netns)

set(_vendors)
if(TARGET kairos_dds_cyclone)
  list(APPEND _vendors cyclone)
endif()
if(TARGET kairos_dds_fastdds)
  list(APPEND _vendors fastdds)
endif()

# Relay: RTT and loss through kairos-netem vs configured.
if(TARGET kairos-netping)
  kairos_dist_test(relay.ping 120 ping)
endif()

# Probe writer in one namespace, reader in another: every vendor pair, with
# and without a relay (5 ms one-way, 1 % loss each way). Every test has its own
# domain id (kairos_reserve_domains), although each runs in namespaces of its own.
if(TARGET kairos-dds-probe)
  foreach(w ${_vendors})
    foreach(r ${_vendors})
      foreach(mode direct impaired)
        kairos_reserve_domains(_domain 1)
        kairos_dist_test(probe.${w}-${r}.${mode} 90 probe ${w} ${r} ${mode} ${_domain})
      endforeach()
    endforeach()
  endforeach()
endif()

# The real processes via `kairos run --only ...`, one launcher per namespace.
if(TARGET kairos AND TARGET kairos-sim AND TARGET kairos-planner AND TARGET kairos-agent)
  set(_specs ${_vendors})
  list(LENGTH _vendors _nv)
  if(_nv EQUAL 2)
    list(APPEND _specs mixed)
  endif()
  foreach(v ${_specs})
    kairos_reserve_domains(_domain 2)
    kairos_dist_test(catch.${v} 240 catch ${v} ${_domain})
    math(EXPR _domain "${_domain} + 1")
    kairos_dist_test(lockstep_impaired.${v} 300 lockstep-impaired ${v} ${_domain})
    # retry: the sim names an agent dead when its Status liveliness (400 ms
    # lease, asserted every 100 ms) lapses, a wall-clock rule even in
    # lockstep; through the user-space relay on a loaded machine a >400 ms
    # stall of the relay or an agent happens (seen: both vehicles lost at
    # once, 0.05x real time), which the test cannot prevent.
    set_tests_properties(distributed.lockstep_impaired.${v} PROPERTIES LABELS "distributed;retry")
  endforeach()
  # Static discovery across the namespaces (kairos run --discovery peers --peers ...).
  foreach(v ${_specs})
    kairos_reserve_domains(_domain 1)
    kairos_dist_test(catch_peers.${v} 240 catch-peers ${v} ${_domain})
  endforeach()
  list(GET _specs 0 _first)
  kairos_reserve_domains(_domain 2)
  kairos_dist_test(lockstep_plain.${_first} 240 lockstep-plain ${_first} ${_domain})
  math(EXPR _domain "${_domain} + 1")
  kairos_dist_test(n8.${_first} 300 n8 ${_first} ${_domain})
  if(_nv EQUAL 2)
    kairos_reserve_domains(_domain 1)
    kairos_dist_test(subnets 240 subnets ${_domain})
  endif()
  # The README's two-machine procedure across the router, per vendor.
  foreach(v ${_vendors})
    kairos_reserve_domains(_domain 1)
    kairos_dist_test(subnets_run.${v} 240 subnets-run ${v} ${_domain})
  endforeach()
endif()
