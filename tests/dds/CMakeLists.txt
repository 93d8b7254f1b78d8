# DDS conformance suite: one binary, registered once per built vendor.
# Domains: per vendor, 10 ids from kairos_reserve_domains passed as
# KAIROS_DDS_TEST_DOMAIN_BASE (the test cases use base + 0..9).
if(NOT TARGET kairos_dds)
  return()
endif()

add_executable(kairos-dds-conformance test_conformance.cpp)
target_link_libraries(kairos-dds-conformance PRIVATE kairos_dds GTest::gtest_main)
target_compile_definitions(kairos-dds-conformance PRIVATE
  KAIROS_DDS_PROBE_PATH="$<TARGET_FILE:kairos-dds-probe>")
add_dependencies(kairos-dds-conformance kairos-dds-probe)
kairos_warnings(kairos-dds-conformance)

# The 64-process discovery test is CPU-bound (discovery traffic grows as N^2)
# and is registered on its own, RUN_SERIAL, so parallel tests cannot starve it.
function(kairos_dds_conformance vendor)
  kairos_reserve_domains(base 10)
  add_test(NAME dds.conformance.${vendor} COMMAND kairos-dds-conformance --gtest_filter=-*SixtyFour*:*StartToFirstSample*)
  set_tests_properties(dds.conformance.${vendor} PROPERTIES
    LABELS dds TIMEOUT 240
    ENVIRONMENT "KAIROS_DDS=${vendor};KAIROS_DDS_TEST_DOMAIN_BASE=${base}")
  add_test(NAME dds.conformance.${vendor}.discovery64 COMMAND kairos-dds-conformance --gtest_filter=*SixtyFour*)
  set_tests_properties(dds.conformance.${vendor}.discovery64 PROPERTIES
    LABELS dds TIMEOUT 150 RUN_SERIAL TRUE
    ENVIRONMENT "KAIROS_DDS=${vendor};KAIROS_DDS_TEST_DOMAIN_BASE=${base}")
  # Process start to first sample is a wall-clock figure (exec, library
  # loading and participant creation are CPU-bound): labels bench and timing
  # (left out of `./kairos test`: a target of the host, not of the code).
  add_test(NAME dds.conformance.${vendor}.start_to_first_sample COMMAND kairos-dds-conformance --gtest_filter=*StartToFirstSample*)
  set_tests_properties(dds.conformance.${vendor}.start_to_first_sample PROPERTIES
    LABELS "bench;timing" TIMEOUT 120
    ENVIRONMENT "KAIROS_DDS=${vendor};KAIROS_DDS_TEST_DOMAIN_BASE=${base}")
endfunction()

if(TARGET kairos_dds_cyclone)
  kairos_dds_conformance(cyclone)
endif()
if(TARGET kairos_dds_fastdds)
  kairos_dds_conformance(fastdds)
endif()

# The cross-vendor interop suite.
include(${CMAKE_CURRENT_SOURCE_DIR}/interop.cmake)

# agent_node adopting plan revisions (issue #16), once per built vendor.
add_executable(test_agent_replan test_agent_replan.cpp)
target_link_libraries(test_agent_replan PRIVATE kairos_agent_node kairos_plan GTest::gtest_main)
kairos_warnings(test_agent_replan)
foreach(_vendor cyclone fastdds)
  if(TARGET kairos_dds_${_vendor})
    kairos_reserve_domains(_replan_domain 1)
    add_test(NAME dds.agent_replan.${_vendor} COMMAND test_agent_replan)
    set_tests_properties(dds.agent_replan.${_vendor} PROPERTIES
      LABELS dds TIMEOUT 120
      ENVIRONMENT "KAIROS_DDS=${_vendor};KAIROS_AGENT_REPLAN_DOMAIN=${_replan_domain}")
  endif()
endforeach()
