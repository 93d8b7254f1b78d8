add_library(kairos_world STATIC src/world.cpp src/target.cpp)
target_include_directories(kairos_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_world PUBLIC kairos_dynamics)
kairos_warnings(kairos_world)
