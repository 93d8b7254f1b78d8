# Unit tests of agent/control (the model-free quaternion SMC). Included from
# tests/unit/CMakeLists.txt; every test carries the label "unit".
foreach(_kairos_ctl_test test_tbg test_attitude_smc test_control_desired_attitude test_control_position_smc
        test_closed_loop_missions test_lee)
  add_executable(${_kairos_ctl_test} ${CMAKE_CURRENT_LIST_DIR}/${_kairos_ctl_test}.cpp)
  target_link_libraries(${_kairos_ctl_test} PRIVATE GTest::gtest_main kairos_control kairos_dynamics kairos_plan)
  kairos_warnings(${_kairos_ctl_test})
  gtest_discover_tests(${_kairos_ctl_test} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
endforeach()

# The airframe envelope through whole catch runs (world + pilot + scenario).
add_executable(test_control_envelope ${CMAKE_CURRENT_LIST_DIR}/test_control_envelope.cpp)
target_link_libraries(test_control_envelope PRIVATE GTest::gtest_main kairos_pilot kairos_scenario kairos_world)
target_compile_definitions(test_control_envelope PRIVATE KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
kairos_warnings(test_control_envelope)
gtest_discover_tests(test_control_envelope PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
