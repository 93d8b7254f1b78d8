add_executable(kairos src/main.cpp src/inprocess.cpp)
target_link_libraries(kairos PRIVATE kairos_scenario kairos_pilot kairos_world kairos_record CLI11::CLI11)
target_compile_definitions(kairos PRIVATE KAIROS_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
kairos_warnings(kairos)
