add_library(kairos_pilot STATIC src/pilot.cpp)
target_include_directories(kairos_pilot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_pilot PUBLIC kairos_control kairos_plan)
kairos_warnings(kairos_pilot)
