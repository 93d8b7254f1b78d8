# Micro-benchmarks of the pure code (Google Benchmark): kairos-bench-micro.
# The controller benchmarks are built only when agent/control provides the
# kairos_control target (it is added before bench/ by the root CMakeLists).
find_package(benchmark REQUIRED)

add_executable(kairos-bench-micro micro_bench.cpp)
target_link_libraries(kairos-bench-micro PRIVATE benchmark::benchmark kairos_dynamics kairos_core)
if(TARGET kairos_control)
  target_link_libraries(kairos-bench-micro PRIVATE kairos_control)
  target_compile_definitions(kairos-bench-micro PRIVATE KAIROS_BENCH_WITH_CONTROL=1)
endif()
kairos_warnings(kairos-bench-micro)

# ---- transport benchmarks of the real processes (kairos-bench) -------------
# kairos-bench latency|scale drives kairos-sim/-agent/-planner and `kairos run`;
# the raw baselines talk to each vendor's own API with the generated types of
# idl/kairos.idl (never through dds/).
find_package(Threads REQUIRED)
find_package(CycloneDDS QUIET)
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
add_executable(kairos-bench src/kairos_bench.cpp src/network.cpp src/proc.cpp)
target_link_libraries(kairos-bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json kairos_scenario kairos_node_common kairos_shm)
target_compile_definitions(kairos-bench PRIVATE KAIROS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
kairos_warnings(kairos-bench)
# The plot script next to the executables (kairos-bench looks there first).
configure_file(plot_bench.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/plot_bench.py COPYONLY)

if(TARGET kairos_cyclone_types AND TARGET kairos_msg_cyclone AND TARGET CycloneDDS::ddsc)
  add_executable(kairos-bench-raw-cyclone raw/raw_cyclone.cpp)
  add_dependencies(kairos-bench-raw-cyclone kairos_msg_cyclone_generate)
  target_include_directories(kairos-bench-raw-cyclone PRIVATE
    $<TARGET_PROPERTY:kairos_msg_cyclone,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(kairos-bench-raw-cyclone PRIVATE kairos_cyclone_types CycloneDDS::ddsc Threads::Threads)
  add_dependencies(kairos-bench kairos-bench-raw-cyclone)
endif()
if(TARGET kairos_fastdds_types AND TARGET fastrtps)
  add_executable(kairos-bench-raw-fastdds raw/raw_fastdds.cpp)
  target_link_libraries(kairos-bench-raw-fastdds PRIVATE kairos_fastdds_types fastrtps fastcdr Threads::Threads)
  target_compile_options(kairos-bench-raw-fastdds PRIVATE -w)  # Fast DDS headers
  add_dependencies(kairos-bench kairos-bench-raw-fastdds)
  # The secure start of N Fast DDS participants with the vendor alone
  # (bench/secure_start.sh; bench/FINDINGS.md "Fast DDS secure start").
  add_executable(kairos-bench-secure-start-fastdds raw/secure_start_fastdds.cpp)
  target_link_libraries(kairos-bench-secure-start-fastdds PRIVATE fastrtps fastcdr Threads::Threads)
  target_compile_options(kairos-bench-secure-start-fastdds PRIVATE -w)  # Fast DDS headers
endif()

# Trajectory-row formatting: snprintf("%.9g") vs std::to_chars (bench/FINDINGS.md F1).
add_executable(kairos-bench-format src/format_bench.cpp)
target_link_libraries(kairos-bench-format PRIVATE benchmark::benchmark)
kairos_warnings(kairos-bench-format)
