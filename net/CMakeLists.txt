# kairos-netem (userspace L2 impairment relay for kernels without sch_netem),
# its pure impairment model, and kairos-netping (UDP echo ping) for the
# network-namespace harness in tests/distributed.
add_library(kairos_netem_core STATIC src/netem.cpp)
target_include_directories(kairos_netem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_netem_core PUBLIC kairos_core)
kairos_warnings(kairos_netem_core)

if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_executable(kairos-netem src/relay_main.cpp)
  target_link_libraries(kairos-netem PRIVATE kairos_netem_core CLI11::CLI11)
  kairos_warnings(kairos-netem)

  add_executable(kairos-netping src/netping_main.cpp)
  target_link_libraries(kairos-netping PRIVATE CLI11::CLI11)
  kairos_warnings(kairos-netping)
endif()
