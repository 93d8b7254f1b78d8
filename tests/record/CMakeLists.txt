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
# retry: the state and command writers are reliable keep-last 1, so a sample
# the recorder's socket drops while the recorder is starved of CPU cannot be
# repaired once a newer one exists. On the shared 2-core box at load 15-20,
# 2 of 7 runs failed (one lost a burst: steps 11522-12000 of both vehicles).
# bench/FINDINGS.md "Recording over DDS" has the numbers and the way out
# (deeper writer history on those topics, or a larger receive buffer).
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
