# agent/control: the model-free quaternion sliding-mode controller of the paper
# (attitude SMC, position SMC, desired attitude from u, time base generator),
# the Lee SE(3) geometric controller, and the choice between them.
# Pure code: Eigen and kairos_core only (no DDS, clocks, threads, I/O, logging).
add_library(kairos_control STATIC
  src/tbg.cpp
  src/attitude_smc.cpp
  src/position_smc.cpp
  src/desired_attitude.cpp
  src/controller.cpp
  src/gains.cpp
  src/lee.cpp
  src/vehicle_controller.cpp)
target_include_directories(kairos_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kairos_control PUBLIC kairos_core)
kairos_warnings(kairos_control)
# The name find_package(kairos) gives it (cmake/KairosInstall.cmake).
add_library(kairos::control ALIAS kairos_control)
