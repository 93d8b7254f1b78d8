# kairos-netem's pure impairment model (net/): delay queue, loss, token bucket.
if(TARGET kairos_netem_core)
  add_executable(test_netem ${CMAKE_CURRENT_LIST_DIR}/test_netem.cpp)
  target_link_libraries(test_netem PRIVATE kairos_netem_core GTest::gtest_main)
  kairos_warnings(test_netem)
  gtest_discover_tests(test_netem PROPERTIES LABELS unit)
endif()
