# The sim's loss detector (kairos_loss) on synthetic event sequences, and its
# rule for whether a command sample answers a step (sim/node/src/command_slot.hpp).
add_executable(test_loss_detector ${CMAKE_CURRENT_LIST_DIR}/test_loss_detector.cpp)
target_link_libraries(test_loss_detector PRIVATE kairos_loss GTest::gtest_main)
kairos_warnings(test_loss_detector)
gtest_discover_tests(test_loss_detector PROPERTIES LABELS unit)

add_executable(test_command_slot ${CMAKE_CURRENT_LIST_DIR}/test_command_slot.cpp)
target_include_directories(test_command_slot PRIVATE ${PROJECT_SOURCE_DIR}/sim/node/src)
target_link_libraries(test_command_slot PRIVATE kairos_dds_api kairos_dynamics GTest::gtest_main)
kairos_warnings(test_command_slot)
gtest_discover_tests(test_command_slot PROPERTIES LABELS unit)
