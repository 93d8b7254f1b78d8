# Unit tests of the pure plant-side code: core quaternion helpers and
# sim/dynamics (rigid body, disturbances, actuators, sensor noise).
# Included from tests/unit/CMakeLists.txt; all tests carry the label "unit".
foreach(_kairos_plant_test test_quaternion test_dynamics test_sensor_noise)
  add_executable(${_kairos_plant_test} ${CMAKE_CURRENT_LIST_DIR}/${_kairos_plant_test}.cpp)
  target_link_libraries(${_kairos_plant_test} PRIVATE GTest::gtest_main kairos_dynamics kairos_core)
  kairos_warnings(${_kairos_plant_test})
  gtest_discover_tests(${_kairos_plant_test} PROPERTIES LABELS unit)
endforeach()
# The sim's target (sim/world): drift, gusts, path, fixes.
add_executable(test_target_motion ${CMAKE_CURRENT_LIST_DIR}/test_target_motion.cpp)
target_link_libraries(test_target_motion PRIVATE GTest::gtest_main kairos_world)
kairos_warnings(test_target_motion)
gtest_discover_tests(test_target_motion PROPERTIES LABELS unit)
