cmake_minimum_required(VERSION 3.16)
project(kairos VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the in-process scale targets and the lockstep determinism
# checks are measured on optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(KAIROS_WITH_CYCLONEDDS "Build the Cyclone DDS backend (when found)" ON)
option(KAIROS_WITH_FASTDDS "Build the Fast DDS backend (when found)" ON)
option(KAIROS_BUILD_TESTS "Build the test suite" ON)
option(KAIROS_BUILD_BENCH "Build the benchmarks" ON)

# Determinism: the lockstep DDS run must reproduce the in-process run bit for
# bit, so no floating-point contraction that could differ between two builds
# of the same expression.
add_compile_options(-ffp-contract=off)

# Sanitizer builds: -DKAIROS_SANITIZE=address,undefined or =thread (one build
# directory each; the suppressions for uninstrumented vendor code are in
# tests/sanitizers/). UB findings abort so a test fails rather than logs.
set(KAIROS_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")
if(KAIROS_SANITIZE)
  if(KAIROS_SANITIZE MATCHES "thread" AND KAIROS_SANITIZE MATCHES "address")
    message(FATAL_ERROR "KAIROS_SANITIZE: thread cannot be combined with address; use two build directories")
  endif()
  set(_kairos_san -fsanitize=${KAIROS_SANITIZE} -fno-omit-frame-pointer)
  if(KAIROS_SANITIZE MATCHES "undefined")
    list(APPEND _kairos_san -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${_kairos_san})
  add_link_options(${_kairos_san})
endif()

function(kairos_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wconversion -Wno-sign-conversion)
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

if(KAIROS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  if(KAIROS_SANITIZE)
    # A sanitized test binary starts several times slower, and on a loaded
    # machine gtest's build-time listing (5 s limit) timed out and failed the
    # build. Sanitizer builds list the tests when ctest runs them (PRE_TEST)
    # and give the listing a minute; a -D on the command line still wins.
    if(NOT DEFINED CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE)
      set(CMAKE_GTEST_DISCOVER_TESTS_DISCOVERY_MODE PRE_TEST)
    endif()
    function(gtest_discover_tests target)
      _gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 ${ARGN})
    endfunction()
  endif()
endif()

# Every component; a missing one is a configure error, never a smaller build.
foreach(dir core sim/dynamics sim/world sim/record agent/control agent/pilot planner/plan scenario dds wire mcap security node/common sim/node agent/node planner/node record/common record/node record/bridge launch net fuzz)
  add_subdirectory(${dir})
endforeach()
include(cmake/KairosInstall.cmake)
if(KAIROS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(KAIROS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
