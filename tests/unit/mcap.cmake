# The MCAP writer (kairos_mcap): record layout, CRCs, chunk boundaries,
# compression round trips, bounded memory, errors; the kairos CDR layouts.
add_executable(test_mcap ${CMAKE_CURRENT_LIST_DIR}/test_mcap.cpp)
target_link_libraries(test_mcap PRIVATE kairos_mcap PkgConfig::KAIROS_LZ4 PkgConfig::KAIROS_ZSTD GTest::gtest_main)
target_compile_definitions(test_mcap PRIVATE KAIROS_IDL_PATH="${PROJECT_SOURCE_DIR}/idl/kairos.idl")
kairos_warnings(test_mcap)
gtest_discover_tests(test_mcap PROPERTIES LABELS unit)
