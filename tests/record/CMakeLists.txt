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
# decoded VehicleState equal to the measured state in trajectory.csv.
set(_run ${CMAKE_CURRENT_BINARY_DIR}/inprocess_run)
add_test(NAME record_inprocess_run
  COMMAND kairos run ${PROJECT_SOURCE_DIR}/scenarios/catch.yaml --inprocess --record --no-plot --out ${_run})
set_tests_properties(record_inprocess_run PROPERTIES LABELS record FIXTURES_SETUP record_inprocess TIMEOUT 60)
add_test(NAME record_inprocess_foxglove COMMAND ${KAIROS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs ${_run}/run.mcap --csv ${_run}/trajectory.csv)
set_tests_properties(record_inprocess_foxglove PROPERTIES LABELS record FIXTURES_REQUIRED record_inprocess TIMEOUT 60)
