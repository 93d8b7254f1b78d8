# Process boundaries the build enforces (label `build`): kairos-agent holds no
# plant code, kairos-sim no controller code. Checked twice: on the CMake target
# graph (what each executable links, transitively) and on the linked binaries'
# symbols (nm), which also catches plant or controller code that reaches an
# executable through a header or a library not named here.
#
# Plant:      kairos_dynamics, kairos_world   (namespaces kairos::dynamics, kairos::world)
# Controller: kairos_control, kairos_pilot    (namespaces kairos::control, kairos::agent)

# Every target `tgt` links, directly or transitively, into `out`.
function(kairos_link_closure tgt out)
  set(seen "")
  set(todo ${tgt})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      list(APPEND todo ${aliased})
      continue()
    endif()
    get_target_property(type ${t} TYPE)
    set(deps "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    foreach(d IN LISTS deps)
      # PRIVATE dependencies of a static library appear as $<LINK_ONLY:d>.
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" d "${d}")
      if(NOT d MATCHES "^\\$<")
        list(APPEND todo ${d})
      endif()
    endforeach()
  endwhile()
  list(REMOVE_ITEM seen ${tgt})
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

set(_plant_targets kairos_dynamics kairos_world)
set(_controller_targets kairos_control kairos_pilot)
set(_plant_symbols "kairos::(dynamics|world)::")
set(_controller_symbols "kairos::(control|agent)::")

# name  executable  required targets  forbidden targets  required symbols  forbidden symbols
foreach(_case "agent;kairos-agent;_controller_targets;_plant_targets;_controller_symbols;_plant_symbols"
              "sim;kairos-sim;_plant_targets;_controller_targets;_plant_symbols;_controller_symbols")
  list(GET _case 0 _name)
  list(GET _case 1 _exe)
  list(GET _case 2 _req_t)
  list(GET _case 3 _bad_t)
  list(GET _case 4 _req_s)
  list(GET _case 5 _bad_s)
  if(NOT TARGET ${_exe})
    message(FATAL_ERROR "tests/boundaries: target ${_exe} is not defined (renamed? update this file)")
  endif()
  kairos_link_closure(${_exe} _links)
  set(_links_file ${CMAKE_CURRENT_BINARY_DIR}/${_exe}.links)
  string(REPLACE ";" "\n" _links_text "${_links}")
  file(WRITE ${_links_file} "${_links_text}\n")
  add_test(NAME boundaries.links.${_name}
           COMMAND ${CMAKE_COMMAND} -DLINKS_FILE=${_links_file} -DTARGET=${_exe}
                   "-DREQUIRED=${${_req_t}}" "-DFORBIDDEN=${${_bad_t}}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_links.cmake)
  add_test(NAME boundaries.symbols.${_name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh ${CMAKE_NM} $<TARGET_FILE:${_exe}> "${${_req_s}}" "${${_bad_s}}")
  set_tests_properties(boundaries.links.${_name} boundaries.symbols.${_name} PROPERTIES LABELS build TIMEOUT 60)
endforeach()

# The views themselves: each reads its own sections and agrees with the whole file.
add_executable(test_scenario_views test_scenario_views.cpp)
target_link_libraries(test_scenario_views PRIVATE kairos_scenario GTest::gtest_main)
target_compile_definitions(test_scenario_views PRIVATE KAIROS_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
kairos_warnings(test_scenario_views)
gtest_discover_tests(test_scenario_views PROPERTIES LABELS unit)
