add_library(kairos_core STATIC src/quaternion.cpp)
target_include_directories(kairos_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_core PUBLIC Eigen3::Eigen)
kairos_warnings(kairos_core)
