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
