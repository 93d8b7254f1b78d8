# Fuzz targets: each is a libFuzzer entry point (LLVMFuzzerTestOneInput).
#  * default build (any compiler): each target links driver.cpp, which runs
#    the seed corpus plus KAIROS_FUZZ_RUNS seeded mutations, so `ctest -L fuzz`
#    runs them in the normal build;
#  * -DKAIROS_FUZZ=ON with CC=clang CXX=clang++: real libFuzzer, and the
#    targets plus the libraries they exercise are built with
#    -fsanitize=fuzzer(-no-link),address,undefined. See README.md.
option(KAIROS_FUZZ "Build the fuzz targets with libFuzzer, ASan and UBSan (clang only)" OFF)
set(KAIROS_FUZZ_RUNS 10000 CACHE STRING "Mutated inputs per fuzz target in ctest -L fuzz")

set(_fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
# target -> libraries it links -> extra corpus directories / dictionary
set(_fuzz_targets scenario wire plan cli mcap)
set(_fuzz_libs_scenario kairos_scenario)
set(_fuzz_libs_wire kairos_wire)
set(_fuzz_libs_plan kairos_plan kairos_pilot)
set(_fuzz_libs_cli kairos_launch_cli kairos_agent_node)
set(_fuzz_libs_mcap kairos_mcap)
set(_fuzz_seed_scenario ${PROJECT_SOURCE_DIR}/scenarios)

if(KAIROS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KAIROS_FUZZ=ON needs clang (CC=clang CXX=clang++; Debian packages clang, libclang-rt-14-dev)")
  endif()
  set(_fuzz_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # The code under test, not only the targets, carries coverage and sanitizers
  # (not the DDS libraries: the backend plugins link them and the targets never
  # call them).
  foreach(lib kairos_core kairos_plan kairos_wire kairos_scenario kairos_scenario_core kairos_scenario_sim
          kairos_scenario_agent kairos_control kairos_pilot kairos_dynamics kairos_world
          kairos_record kairos_launch_cli kairos_agent_node kairos_node_common kairos_mcap)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_san})
    endif()
  endforeach()
else()
  add_library(kairos_fuzz_driver STATIC driver.cpp)
  kairos_warnings(kairos_fuzz_driver)
endif()

foreach(t ${_fuzz_targets})
  set(_ok TRUE)
  foreach(lib ${_fuzz_libs_${t}})
    if(NOT TARGET ${lib})
      set(_ok FALSE)
    endif()
  endforeach()
  if(NOT _ok)
    message(STATUS "kairos: fuzz_${t} not built (needs ${_fuzz_libs_${t}})")
    continue()
  endif()
  add_executable(fuzz_${t} ${t}_fuzz.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE ${_fuzz_libs_${t}})
  kairos_warnings(fuzz_${t})
  if(KAIROS_FUZZ)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${_fuzz_san})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${_fuzz_san})
  else()
    target_link_libraries(fuzz_${t} PRIVATE kairos_fuzz_driver)
    # Bounds-checked std::array / std::vector in the targets' own code.
    target_compile_definitions(fuzz_${t} PRIVATE _GLIBCXX_ASSERTIONS)
  endif()
  if(KAIROS_BUILD_TESTS)
    set(_dict "")
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
      set(_dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
    endif()
    # libFuzzer writes new inputs to the first directory: a build-tree one, so
    # the seed corpus in the repository is only read.
    set(_work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${t})
    file(MAKE_DIRECTORY ${_work})
    add_test(NAME fuzz.${t}
             COMMAND fuzz_${t} -runs=${KAIROS_FUZZ_RUNS} -seed=1 -timeout=10 ${_dict} ${_work} ${_fuzz_corpus}/${t}
                     ${_fuzz_seed_${t}}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endforeach()
