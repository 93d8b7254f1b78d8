# Cross-vendor interop suite (ctest -L interop), included by tests/dds/CMakeLists.txt.
#
# For every message type, a Cyclone DDS writer process -> a Fast DDS reader
# process and the reverse, in both start orders (writer first, reader first).
# kairos-dds-probe validates every field of every sample against the shared
# test pattern; interop/interop_pair.sh runs both processes under `timeout` and
# checks that the first sample arrives within 2 s of the later start.
# Each test has its own domain id (kairos_reserve_domains, tests/CMakeLists.txt).
if(NOT (TARGET kairos_dds_cyclone AND TARGET kairos_dds_fastdds AND TARGET kairos-dds-probe))
  message(STATUS "kairos: interop tests need both DDS backends and kairos-dds-probe; skipped")
  return()
endif()

set(_kairos_interop_script ${CMAKE_CURRENT_LIST_DIR}/interop/interop_pair.sh)

foreach(type state command plan swarm status)
  foreach(direction "cyclone;fastdds" "fastdds;cyclone")
    list(GET direction 0 _w)
    list(GET direction 1 _r)
    foreach(order writer-first reader-first)
      set(_name dds.interop.${type}.${_w}_to_${_r}.${order})
      kairos_reserve_domains(_kairos_interop_domain 1)
      add_test(NAME ${_name}
        COMMAND ${_kairos_interop_script} $<TARGET_FILE:kairos-dds-probe> ${_w} ${_r} ${type} ${order}
                ${_kairos_interop_domain} 500)
      set_tests_properties(${_name} PROPERTIES
        LABELS "interop;dds"
        TIMEOUT 60
        # kairos defaults: a user's Cyclone URI or SHM switch must not change the test.
        ENVIRONMENT "CYCLONEDDS_URI=;KAIROS_TRANSPORT=")
    endforeach()
  endforeach()
endforeach()
