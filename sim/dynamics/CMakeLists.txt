add_library(kairos_dynamics STATIC src/rigid_body.cpp src/sensor_noise.cpp)
target_include_directories(kairos_dynamics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_dynamics PUBLIC kairos_core)
kairos_warnings(kairos_dynamics)
