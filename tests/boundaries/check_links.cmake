# Process boundary on the CMake target graph, as written at configure time by
# tests/boundaries/CMakeLists.txt: LINKS_FILE lists every target that TARGET
# links, directly or through other targets.
#   cmake -DLINKS_FILE=f -DTARGET=t -DREQUIRED="a;b" -DFORBIDDEN="c;d" -P check_links.cmake
cmake_minimum_required(VERSION 3.16)
file(STRINGS "${LINKS_FILE}" links)
foreach(r IN LISTS REQUIRED)
  if(NOT r IN_LIST links)
    message(FATAL_ERROR "FAIL: ${TARGET} does not link ${r}; links: ${links}")
  endif()
endforeach()
set(bad "")
foreach(f IN LISTS FORBIDDEN)
  if(f IN_LIST links)
    list(APPEND bad ${f})
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "FAIL: ${TARGET} links ${bad} (another process's code); its link closure: ${links}")
endif()
message(STATUS "ok: ${TARGET} links ${REQUIRED}, none of ${FORBIDDEN}")
