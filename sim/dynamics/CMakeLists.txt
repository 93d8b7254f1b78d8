add_library(kairos_dynamics STATIC src/rigid_body.cpp src/sensor_noise.cpp)
target_include_directories(kairos_dynamics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kairos_dynamics PUBLIC kairos_core)
kairos_warnings(kairos_dynamics)
# The name find_package(kairos) gives it (cmake/KairosInstall.cmake).
add_library(kairos::dynamics ALIAS kairos_dynamics)
