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

foreach(dir unit inprocess dds system distributed bench boundaries install record security)
  add_subdirectory(${dir})
endforeach()

get_property(_kairos_domains_end GLOBAL PROPERTY KAIROS_TEST_NEXT_DOMAIN)
math(EXPR _kairos_domains_last "${_kairos_domains_end} - 1")
message(STATUS "kairos tests: DDS domain ids 1..${_kairos_domains_last} reserved")
include(${CMAKE_CURRENT_LIST_DIR}/sanitizers/sanitizers.cmake)
