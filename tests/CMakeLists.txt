# Test tree: unit/ (pure code), inprocess/ (the kairos command line, no DDS),
# dds/ (per vendor and cross-vendor), system/ (processes), distributed/
# (network namespaces), bench/ (benchmark smoke runs and wall-clock figures).
# Each folder owns its CMakeLists and labels its tests. A folder or source
# that is missing is a configure error, never a silently smaller suite.
#
# Labels: unit, inprocess, dds, interop, system, distributed, bench, and
# `retry`: the few tests whose outcome depends on network or scheduler timing
# that the test cannot control; `./kairos test` runs every other test once and
# reruns only these on failure (printing how many needed it). Each test gets
# `retry` only with a comment where it is registered saying why.

# DDS domain ids: one allocator for every test and benchmark run, so that no
# two tests running under `ctest -j` share a domain (they would discover each
# other). kairos_reserve_domains(<var> <count>) sets <var> to the first of
# <count> consecutive ids reserved for the caller alone. Ids 1..232 are valid
# on both vendors (0, everyone's default, is left out); the configure fails
# when the suite needs more.
set_property(GLOBAL PROPERTY KAIROS_TEST_NEXT_DOMAIN 1)
function(kairos_reserve_domains var count)
  get_property(_first GLOBAL PROPERTY KAIROS_TEST_NEXT_DOMAIN)
  math(EXPR _end "${_first} + ${count}")
  if(_end GREATER 233)
    message(FATAL_ERROR "kairos tests: ${count} more DDS domain ids requested from ${_first}, past the last valid id 232; "
                        "give fewer ids to the tests (tests/CMakeLists.txt, kairos_reserve_domains)")
  endif()
  set_property(GLOBAL PROPERTY KAIROS_TEST_NEXT_DOMAIN ${_end})
  set(${var} ${_first} PARENT_SCOPE)
endfunction()

# ctest TIMEOUTs in the labels the sanitizer builds run (unit, inprocess,
# system) are written for the normal build; kairos_timeout(<var> <seconds>)
# sets <var> to them stretched as the sanitizers slow the code (TSan 5-15x,
# ASan about 2x). The same factor reaches the tests' own per-process bounds
# as KAIROS_TEST_TIMEOUT_SCALE (sanitizers/sanitizers.cmake).
if(KAIROS_SANITIZE MATCHES "thread")
  set(KAIROS_TEST_TIMEOUT_SCALE 4)
elseif(KAIROS_SANITIZE)
  set(KAIROS_TEST_TIMEOUT_SCALE 2)
else()
  set(KAIROS_TEST_TIMEOUT_SCALE 1)
endif()
function(kairos_timeout var seconds)
  math(EXPR _t "${seconds} * ${KAIROS_TEST_TIMEOUT_SCALE}")
  set(${var} ${_t} PARENT_SCOPE)
endfunction()

# A gtest binary that runs kairos executables:
#   kairos_process_test(<name> SOURCES <src>... LABELS <labels> TIMEOUT <s>
#                       [DOMAINS <n>] [DEPENDS <target>...] [BINS <target>...]
#                       [LIBS <lib>...] [FILTER <gtest filter>] [PROPERTIES <p>...])
# links gtest, nlohmann_json and tests/support; defines KAIROS_SCENARIO_DIR,
# KAIROS_TEST_<VENDOR>=1 for each vendor built, KAIROS_TEST_DOMAIN_BASE (the
# first of DOMAINS ids from kairos_reserve_domains) and, for each target of
# BINS, KAIROS_<TARGET>_BIN its path (kairos-sim: KAIROS_SIM_BIN, kairos:
# KAIROS_BIN, kairos-dds-probe: KAIROS_PROBE_BIN); builds after BINS and
# DEPENDS; registers every case with gtest_discover_tests under LABELS with
# TIMEOUT seconds stretched by kairos_timeout.
function(kairos_process_test name)
  cmake_parse_arguments(PARSE_ARGV 1 A "" "LABELS;TIMEOUT;DOMAINS;FILTER" "SOURCES;DEPENDS;BINS;LIBS;PROPERTIES")
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json Threads::Threads ${A_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  if(A_DOMAINS)
    kairos_reserve_domains(_base ${A_DOMAINS})
    target_compile_definitions(${name} PRIVATE KAIROS_TEST_DOMAIN_BASE=${_base})
  endif()
  foreach(_v cyclone fastdds)
    if(TARGET kairos_dds_${_v})
      string(TOUPPER ${_v} _V)
      target_compile_definitions(${name} PRIVATE KAIROS_TEST_${_V}=1)
    endif()
  endforeach()
  foreach(_bin ${A_BINS})
    string(REGEX REPLACE "^kairos-?(dds-)?" "" _short ${_bin})
    string(TOUPPER "${_short}" _short)
    if(_short STREQUAL "")
      set(_def KAIROS_BIN)
    else()
      set(_def KAIROS_${_short}_BIN)
    endif()
    target_compile_definitions(${name} PRIVATE ${_def}="$<TARGET_FILE:${_bin}>")
  endforeach()
  if(A_BINS OR A_DEPENDS)
    add_dependencies(${name} ${A_BINS} ${A_DEPENDS})
  endif()
  kairos_warnings(${name})
  kairos_timeout(_timeout ${A_TIMEOUT})
  set(_filter)
  if(A_FILTER)
    set(_filter TEST_FILTER "${A_FILTER}")
  endif()
  # NO_PRETTY_VALUES: a value-parameterized case is named by its test's name
  # generator (e.g. LockstepReplan.<case>/cyclone), without "# GetParam() = ...".
  gtest_discover_tests(${name} ${_filter} NO_PRETTY_VALUES PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${_timeout}
                       ${A_PROPERTIES})
endfunction()

foreach(dir unit inprocess dds system distributed bench boundaries install record security)
  add_subdirectory(${dir})
endforeach()

get_property(_kairos_domains_end GLOBAL PROPERTY KAIROS_TEST_NEXT_DOMAIN)
math(EXPR _kairos_domains_last "${_kairos_domains_end} - 1")
message(STATUS "kairos tests: DDS domain ids 1..${_kairos_domains_last} reserved")
include(${CMAKE_CURRENT_LIST_DIR}/sanitizers/sanitizers.cmake)
