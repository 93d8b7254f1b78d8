# `kairos sweep`'s pure part (launch/sweep): case sampling, one case flown and
# judged, the command delay, sweep.json. Included from tests/unit/CMakeLists.txt.
add_executable(test_sweep ${CMAKE_CURRENT_LIST_DIR}/test_sweep.cpp)
target_link_libraries(test_sweep PRIVATE GTest::gtest_main kairos_sweep nlohmann_json::nlohmann_json)
target_compile_definitions(test_sweep PRIVATE KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
kairos_warnings(test_sweep)
gtest_discover_tests(test_sweep PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
