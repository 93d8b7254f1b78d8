# The sim's loss detector (kairos_loss), on synthetic event sequences.
add_executable(test_loss_detector ${CMAKE_CURRENT_LIST_DIR}/test_loss_detector.cpp)
target_link_libraries(test_loss_detector PRIVATE kairos_loss GTest::gtest_main)
kairos_warnings(test_loss_detector)
gtest_discover_tests(test_loss_detector PROPERTIES LABELS unit)
