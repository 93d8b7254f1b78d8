add_library(kairos_core STATIC src/quaternion.cpp)
target_include_directories(kairos_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kairos_core PUBLIC Eigen3::Eigen)
# The headers are C++17; a consumer of the installed package gets it too.
target_compile_features(kairos_core PUBLIC cxx_std_17)
kairos_warnings(kairos_core)
# The name find_package(kairos) gives it (cmake/KairosInstall.cmake).
add_library(kairos::core ALIAS kairos_core)
