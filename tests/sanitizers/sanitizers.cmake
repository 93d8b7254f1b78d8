# Runtime options for the sanitizer builds (-DKAIROS_SANITIZE=..., see the top
# CMakeLists.txt). ctest executes the generated file below while it reads the
# test tree, so the variables it sets are in the environment of every test and
# of every process a test starts (kairos-sim, -agent, -planner, `kairos run`).
#   halt_on_error / exitcode: a report fails the process (and so its test).
#   KAIROS_TEST_TIMEOUT_SCALE: tests/support/process.hpp stretches the
#   per-process timeouts by it (TSan runs the code 5-15x slower).
if(NOT KAIROS_SANITIZE)
  return()
endif()
set(_supp ${CMAKE_CURRENT_LIST_DIR})
set(_env "")
if(KAIROS_SANITIZE MATCHES "address")
  # new_delete_type_mismatch=0: libfastrtps 2.9 (Debian, uninstrumented) frees
  # its StatisticsReaderImpl/StatisticsWriterImpl bases with a sized delete of
  # the wrong size when a DataReader/DataWriter is destroyed; every frame of the
  # report is inside libfastrtps. Other ASan checks stay on for that code too.
  string(APPEND _env "set(ENV{ASAN_OPTIONS} \"detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0:new_delete_type_mismatch=0\")\n")
  string(APPEND _env "set(ENV{LSAN_OPTIONS} \"suppressions=${_supp}/lsan.supp:print_suppressions=0\")\n")
endif()
if(KAIROS_SANITIZE MATCHES "undefined")
  string(APPEND _env "set(ENV{UBSAN_OPTIONS} \"print_stacktrace=1:halt_on_error=1\")\n")
endif()
if(KAIROS_SANITIZE MATCHES "thread")
  string(APPEND _env "set(ENV{TSAN_OPTIONS} \"suppressions=${_supp}/tsan.supp:ignore_noninstrumented_modules=1:halt_on_error=1:exitcode=66:second_deadlock_stack=1:print_suppressions=0\")\n")
endif()
string(APPEND _env "set(ENV{KAIROS_TEST_TIMEOUT_SCALE} ${KAIROS_TEST_TIMEOUT_SCALE})\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sanitizer-env.cmake "${_env}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/sanitizer-env.cmake)
