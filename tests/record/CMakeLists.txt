# MCAP files checked with Foxglove's own readers and decoders (npm packages
# pinned in package.json / package-lock.json, installed by scripts/setup-deps.sh).
find_program(KAIROS_NODE node)

add_executable(kairos-mcap-sample ${CMAKE_CURRENT_SOURCE_DIR}/write_sample.cpp)
target_link_libraries(kairos-mcap-sample PRIVATE kairos_mcap nlohmann_json::nlohmann_json)
kairos_warnings(kairos-mcap-sample)

set(_out ${CMAKE_CURRENT_BINARY_DIR}/sample)
file(MAKE_DIRECTORY ${_out})
add_test(NAME record_sample_write COMMAND kairos-mcap-sample ${_out})
set_tests_properties(record_sample_write PROPERTIES LABELS record FIXTURES_SETUP record_sample TIMEOUT 30)
foreach(c none lz4 zstd)
  add_test(NAME record_foxglove_${c}
    COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs ${_out}/sample-${c}.mcap ${_out}/expected.json ${c})
  set_tests_properties(record_foxglove_${c} PROPERTIES LABELS record FIXTURES_REQUIRED record_sample TIMEOUT 60)
endforeach()

# The in-process run writes run.mcap (every kairos topic) that Foxglove's
# readers open, with every schema parsed, every message decoded and every
# decoded VehicleState equal to the measured state in trajectory.csv, and the
# Foxglove channels (3-D scene, transforms, plot values) there and consistent
# with the raw ones.
set(_run ${CMAKE_CURRENT_BINARY_DIR}/inprocess_run)
add_test(NAME record_inprocess_run
  COMMAND kairos run ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml --inprocess --record --no-plot --out ${_run})
set_tests_properties(record_inprocess_run PROPERTIES LABELS record FIXTURES_SETUP record_inprocess TIMEOUT 60)
add_test(NAME record_inprocess_foxglove COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs ${_run}/run.mcap --csv ${_run}/trajectory.csv --viz)
set_tests_properties(record_inprocess_foxglove PROPERTIES LABELS record FIXTURES_REQUIRED record_inprocess TIMEOUT 60)

# The distributed run with --record: kairos-record, started by the launcher
# before the other processes, writes run.mcap with the same checks, so every
# measured state the sim logged crossed the wire into the file.
kairos_reserve_domains(_record_domain 2)
set(_drun ${CMAKE_CURRENT_BINARY_DIR}/distributed_run)
add_test(NAME record_distributed_run
  COMMAND kairos run ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml --record --no-plot --domain ${_record_domain} --out ${_drun})
set_tests_properties(record_distributed_run PROPERTIES LABELS record FIXTURES_SETUP record_distributed TIMEOUT 120)
add_test(NAME record_distributed_foxglove COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs ${_drun}/run.mcap --csv ${_drun}/trajectory.csv --viz)
# retry: the state and command writers keep dds::kRepairDepth samples and the
# lockstep sim waits (at most 100 ms every kRepairDepth/4 steps) for every
# state to be acknowledged, so the recorder stays within that history unless
# it gets almost no CPU for seconds. Before that pacing, 2 of 2 runs at load
# ~20 lost 3300-3400 of 12001 states per vehicle (the sim outran the recorder);
# with it 1 of 1 passed. Kept in retry until more runs under load show it
# holds (bench/FINDINGS.md "Recording overhead").
set_tests_properties(record_distributed_foxglove PROPERTIES LABELS "record;retry" FIXTURES_REQUIRED record_distributed TIMEOUT 60)

# kairos-record alone on a silent domain: exit 2 after --start-timeout-s, and
# the file it leaves is still complete and indexed.
math(EXPR _silent_domain "${_record_domain} + 1")
set(_silent ${CMAKE_CURRENT_BINARY_DIR}/silent.mcap)
add_test(NAME record_silent_domain
  COMMAND sh -c "$<TARGET_FILE:kairos-record> --domain ${_silent_domain} --start-timeout-s 1 --out ${_silent}; test $? -eq 2")
set_tests_properties(record_silent_domain PROPERTIES LABELS record FIXTURES_SETUP record_silent TIMEOUT 30)
add_test(NAME record_silent_foxglove COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs ${_silent})
set_tests_properties(record_silent_foxglove PROPERTIES LABELS record FIXTURES_REQUIRED record_silent TIMEOUT 60)

# docs/foxglove-layout.json: its panels show channels a recording has (3-D:
# the scene and transforms; Plot: numeric fields of vehicles 0-3, so a
# 4-vehicle catch).
set(_lrun ${CMAKE_CURRENT_BINARY_DIR}/layout_run)
add_test(NAME record_layout_run
  COMMAND kairos run ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml --inprocess --record --agents 4 --no-plot --out ${_lrun})
set_tests_properties(record_layout_run PROPERTIES LABELS record FIXTURES_SETUP record_layout TIMEOUT 60)
add_test(NAME record_layout COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/layout.mjs ${PROJECT_SOURCE_DIR}/docs/foxglove-layout.json ${_lrun}/run.mcap)
set_tests_properties(record_layout PROPERTIES LABELS record FIXTURES_REQUIRED record_layout TIMEOUT 60)

# Ctrl-C during a recorded run: exit 130, and run.mcap is complete and indexed
# (kairos-record took SIGTERM from the launcher and finished the file). Real
# time, so the 12 s run is surely still going when SIGINT comes after 3 s
# and has flown some states by then (3122 here; at least 100 asserted).
kairos_reserve_domains(_interrupt_domain 1)
set(_irun ${CMAKE_CURRENT_BINARY_DIR}/interrupted_run)
add_test(NAME record_interrupted_run
  COMMAND sh -c "rm -rf ${_irun}; $<TARGET_FILE:kairos> run ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml --mode realtime --record --no-plot --domain ${_interrupt_domain} --out ${_irun} & pid=$!; sleep 3; kill -INT $pid; wait $pid; rc=$?; echo \"kairos exited $rc\"; test $rc -eq 130")
set_tests_properties(record_interrupted_run PROPERTIES LABELS record FIXTURES_SETUP record_interrupted TIMEOUT 60)
add_test(NAME record_interrupted_foxglove COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs ${_irun}/run.mcap --min-states 100)
set_tests_properties(record_interrupted_foxglove PROPERTIES LABELS record FIXTURES_REQUIRED record_interrupted TIMEOUT 60)

# The recorder keeps up with N = 16 at 1 kHz real time: for every vehicle,
# run.mcap holds exactly as many states as the sim says it published
# (metrics.json states_published), plus commands and the plan (counts.mjs).
# catch-short.yaml (3 s). The flight's own criteria may fail on a loaded host
# (agents declared lost, the sim then stops publishing to them), so exit 1 is
# accepted: the property is recorded == published, not lateness; exit 2 (the
# recorder failed, middleware) is not.
kairos_reserve_domains(_rt16_domain 1)
set(_rt16 ${CMAKE_CURRENT_BINARY_DIR}/realtime16_run)
add_test(NAME record_realtime16_run
  COMMAND sh -c "rm -rf ${_rt16}; $<TARGET_FILE:kairos> run ${PROJECT_SOURCE_DIR}/tests/distributed/catch-short.yaml --agents 16 --mode realtime --record --no-plot --domain ${_rt16_domain} --out ${_rt16}; rc=$?; echo \"kairos exited $rc\"; test $rc -le 1")
set_tests_properties(record_realtime16_run PROPERTIES LABELS record FIXTURES_SETUP record_rt16 TIMEOUT 120)
add_test(NAME record_realtime16_counts COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/counts.mjs ${_rt16} --vehicles 16)
set_tests_properties(record_realtime16_counts PROPERTIES LABELS record FIXTURES_REQUIRED record_rt16 TIMEOUT 60)

# A multi-host run across network namespaces recorded on the agents' host
# (tests/distributed/run.sh case record; skipped without root / ip netns).
kairos_reserve_domains(_multihost_domain 1)
add_test(NAME record_multihost
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/distributed/run.sh --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          --src ${PROJECT_SOURCE_DIR} record cyclone ${_multihost_domain})
set_tests_properties(record_multihost PROPERTIES LABELS "record;distributed" SKIP_RETURN_CODE 77 TIMEOUT 180
  RESOURCE_LOCK kairos_netns FIXTURES_REQUIRED kairos_netns ENVIRONMENT "KN_WORK=${CMAKE_CURRENT_BINARY_DIR}/netns")
# The live view: Foxglove's own WebSocket client (@foxglove/ws-protocol on
# ws) connected to kairos-foxglove during a real-time catch receives every
# kairos topic advertised as in a recording, decodes vehicle states equal to
# trajectory.csv's, unsubscribes cleanly; a second bridge on the same port
# exits 2; SIGINT exits 130 (tests/record/live.mjs).
kairos_reserve_domains(_live_domain 1)
add_test(NAME record_foxglove_live
  COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/live.mjs --foxglove $<TARGET_FILE:kairos-foxglove>
          --kairos $<TARGET_FILE:kairos> --scenario ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml
          --domain ${_live_domain} --out ${CMAKE_CURRENT_BINARY_DIR}/live)
set_tests_properties(record_foxglove_live PROPERTIES LABELS record TIMEOUT 180)

# The same with DDS Security (Cyclone, encrypted): the run with --secure and
# kairos-foxglove joining as the `monitor` identity (read every topic).
kairos_reserve_domains(_live_secure_domain 1)
set(_live_sec ${CMAKE_CURRENT_BINARY_DIR}/live_secure_pki)
add_test(NAME record_foxglove_live_secure_init
  COMMAND sh -c "rm -rf ${_live_sec}; $<TARGET_FILE:kairos> security init ${_live_sec} --agents 2")
set_tests_properties(record_foxglove_live_secure_init PROPERTIES LABELS "record;security" FIXTURES_SETUP record_live_secure TIMEOUT 60)
add_test(NAME record_foxglove_live_secure
  COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/live.mjs --foxglove $<TARGET_FILE:kairos-foxglove>
          --kairos $<TARGET_FILE:kairos> --scenario ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml
          --domain ${_live_secure_domain} --secure ${_live_sec} --out ${CMAKE_CURRENT_BINARY_DIR}/live_secure)
set_tests_properties(record_foxglove_live_secure PROPERTIES LABELS "record;security" FIXTURES_REQUIRED record_live_secure TIMEOUT 180)
# kairos replay: a recorded catch (kairos run --record over DDS) replayed onto
# another domain drives a passive checker (a second kairos-record) to the same
# samples: every kairos topic, same count, payloads byte-equal, same order
# (replay_check.sh says why --lossless makes that exact under load). The
# source run may end 1 (a success criterion failed: on the shared box an
# agent's 400 ms liveliness lease can lapse): the replay needs a complete
# recording, not a successful catch, and replay_compare.mjs asks for all 7
# kairos topics in it.
kairos_reserve_domains(_replay_domain 3)
math(EXPR _replay_target_domain "${_replay_domain} + 1")
math(EXPR _replay_timing_domain "${_replay_domain} + 2")
set(_rsrc ${CMAKE_CURRENT_BINARY_DIR}/replay_source)
add_test(NAME record_replay_source
  COMMAND sh -c "rm -rf ${_rsrc}; $<TARGET_FILE:kairos> run ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml --record --no-plot --domain ${_replay_domain} --out ${_rsrc}; rc=$?; echo \"kairos run exited $rc\"; test $rc -le 1 && test -s ${_rsrc}/run.mcap")
set_tests_properties(record_replay_source PROPERTIES LABELS record FIXTURES_SETUP record_replay TIMEOUT 120)
add_test(NAME record_replay_same_samples
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/replay_check.sh $<TARGET_FILE:kairos> $<TARGET_FILE:kairos-record> ${KAIROS_NODE}
          ${_rsrc}/run.mcap ${_replay_target_domain} ${CMAKE_CURRENT_BINARY_DIR}/replay_check)
set_tests_properties(record_replay_same_samples PROPERTIES LABELS record FIXTURES_REQUIRED record_replay TIMEOUT 300)
# Bad input: exit 3 and one line, before any DDS traffic (on kairos-mcap-sample's file).
add_test(NAME record_replay_bad_input
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/replay_bad_input.sh $<TARGET_FILE:kairos> ${_out}/sample-zstd.mcap
          ${CMAKE_CURRENT_BINARY_DIR}/replay_bad_input)
set_tests_properties(record_replay_bad_input PROPERTIES LABELS record FIXTURES_REQUIRED record_sample TIMEOUT 60)
# The recorded timing kept: the in-process catch (12 s of log time) replayed
# at --rate 4 takes 3 s of writes (replay_timing.sh has the bounds).
add_test(NAME record_replay_timing
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/replay_timing.sh $<TARGET_FILE:kairos> ${_run}/run.mcap ${_replay_timing_domain} 4)
set_tests_properties(record_replay_timing PROPERTIES LABELS record FIXTURES_REQUIRED record_inprocess TIMEOUT 60)
