add_library(kairos_plan STATIC src/trajectory.cpp src/assignment.cpp src/mission.cpp src/target_estimator.cpp src/catch_replanner.cpp)
target_include_directories(kairos_plan PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kairos_plan PUBLIC kairos_core)
kairos_warnings(kairos_plan)
# The name find_package(kairos) gives it (cmake/KairosInstall.cmake).
add_library(kairos::plan ALIAS kairos_plan)
