# Unit tests of agent/control (the model-free quaternion SMC). Included from
# tests/unit/CMakeLists.txt; every test carries the label "unit".
foreach(_kairos_ctl_test test_tbg test_attitude_smc test_control_desired_attitude test_control_position_smc
        test_closed_loop_missions)
  add_executable(${_kairos_ctl_test} ${CMAKE_CURRENT_LIST_DIR}/${_kairos_ctl_test}.cpp)
  target_link_libraries(${_kairos_ctl_test} PRIVATE GTest::gtest_main kairos_control kairos_dynamics kairos_plan)
  kairos_warnings(${_kairos_ctl_test})
  gtest_discover_tests(${_kairos_ctl_test} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
endforeach()
