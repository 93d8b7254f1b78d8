# metrics.json: every field the Recorder computes and the writer emits.
foreach(t test_metrics_fields test_metrics_json)
  add_executable(${t} ${CMAKE_CURRENT_LIST_DIR}/${t}.cpp)
  target_link_libraries(${t} PRIVATE kairos_record nlohmann_json::nlohmann_json GTest::gtest_main)
  kairos_warnings(${t})
  gtest_discover_tests(${t} PROPERTIES LABELS unit)
endforeach()
