# Wire conversions (kairos_wire): exact, double for double.
add_executable(test_wire ${CMAKE_CURRENT_LIST_DIR}/test_wire.cpp)
target_link_libraries(test_wire PRIVATE kairos_wire kairos_dds_api kairos_scenario GTest::gtest_main)
target_compile_definitions(test_wire PRIVATE KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
kairos_warnings(test_wire)
gtest_discover_tests(test_wire PROPERTIES LABELS unit)


# Each vendor's plain <-> generated conversions (private backend headers), one
# executable per vendor because both vendors' generated headers are kairos.h.
foreach(_v cyclone fastdds)
  if(TARGET kairos_${_v}_convert)
    add_executable(test_wire_${_v} ${CMAKE_CURRENT_LIST_DIR}/test_wire_backend.cpp)
    string(TOUPPER ${_v} _V)
    target_compile_definitions(test_wire_${_v} PRIVATE KAIROS_TEST_${_V})
    target_link_libraries(test_wire_${_v} PRIVATE kairos_${_v}_convert GTest::gtest_main)
    kairos_warnings(test_wire_${_v})
    gtest_discover_tests(test_wire_${_v} TEST_PREFIX wire.${_v}. PROPERTIES LABELS unit)
  endif()
endforeach()
