# The MCAP reader (kairos_mcap reader.hpp) on the writer's files: round trips,
# every truncation and every flipped byte reported; kairos CDR decoding.
add_executable(test_mcap_reader ${CMAKE_CURRENT_LIST_DIR}/test_mcap_reader.cpp)
target_link_libraries(test_mcap_reader PRIVATE kairos_mcap kairos_dds_api GTest::gtest_main)
kairos_warnings(test_mcap_reader)
gtest_discover_tests(test_mcap_reader PROPERTIES LABELS unit)
