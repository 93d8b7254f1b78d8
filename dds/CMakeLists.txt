# kairos DDS layer.
#   kairos_dds_msg      the plain message structs (messages.hpp), header only; their
#                       field lists are generated from idl/kairos.idl at build time
#   kairos_dds_api      vendor-neutral headers + code (messages, vendor/QoS tables, patterns)
#   kairos_dds_cyclone  Cyclone DDS backend (dds/cyclone), links kairos_dds_api
#   kairos_dds_fastdds  Fast DDS backend (dds/fastdds), links kairos_dds_api
#   kairos-dds-<vendor> plugin (MODULE, build/lib/kairos/libkairos-dds-<vendor>.so)
#                       wrapping that backend; loaded with dlopen on first use
#   kairos_dds          the factory make_participant()/available_vendors(), which
#                       loads the plugins. Nodes link only kairos_dds: no process
#                       maps a middleware it does not use.
get_filename_component(_kairos_idl ${CMAKE_CURRENT_SOURCE_DIR}/../idl/kairos.idl ABSOLUTE)
set(KAIROS_IDL_FILE ${_kairos_idl} CACHE INTERNAL "kairos wire contract")

# The IDL's field lists as X-macros (kairos/dds/msg_fields.hpp): the only copy
# of the fields on the C++ side. Regenerated whenever the IDL or the generator
# changes; the file is rewritten only when its text changes.
find_program(KAIROS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(KAIROS_PYTHON3 NAMES python3 REQUIRED)
set(KAIROS_MSG_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(KAIROS_MSG_FIELDS_HPP ${KAIROS_MSG_GEN_DIR}/kairos/dds/msg_fields.hpp)
set(_kairos_msg_gen ${CMAKE_CURRENT_SOURCE_DIR}/../idl/gen_msg_fields.py)
add_custom_command(
  OUTPUT ${KAIROS_MSG_FIELDS_HPP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${KAIROS_MSG_GEN_DIR}/kairos/dds
  COMMAND ${KAIROS_PYTHON3} ${_kairos_msg_gen} ${KAIROS_IDL_FILE} ${KAIROS_MSG_FIELDS_HPP}
  DEPENDS ${KAIROS_IDL_FILE} ${_kairos_msg_gen}
  COMMENT "gen_msg_fields.py: field lists from kairos.idl"
  VERBATIM)
add_custom_target(kairos_msg_fields DEPENDS ${KAIROS_MSG_FIELDS_HPP})
add_library(kairos_dds_msg INTERFACE)
target_include_directories(kairos_dds_msg INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include ${KAIROS_MSG_GEN_DIR})
add_dependencies(kairos_dds_msg kairos_msg_fields)

add_library(kairos_dds_api STATIC
  src/vendor.cpp
  src/messages.cpp
  src/pattern.cpp
  src/discovery.cpp
  src/transport.cpp)
target_include_directories(kairos_dds_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_dds_api PUBLIC kairos_dds_msg Threads::Threads)
# Linked into the executables and into every plugin (each keeps its own copy).
set_target_properties(kairos_dds_api PROPERTIES POSITION_INDEPENDENT_CODE ON)
kairos_warnings(kairos_dds_api)
set(KAIROS_DDS_PLUGIN_OUTPUT ${CMAKE_BINARY_DIR}/lib/kairos)

find_package(Threads REQUIRED)

# --- Cyclone DDS backend (idlc C types generated in build/dds/cyclone) ---
if(KAIROS_WITH_CYCLONEDDS)
  find_package(CycloneDDS QUIET)
  if(CycloneDDS_FOUND)
    add_subdirectory(cyclone)
  else()
    message(STATUS "kairos: Cyclone DDS not found, backend disabled")
  endif()
endif()

# --- Fast DDS backend (owned by dds/fastdds: fastddsgen generation goes in
# dds/fastdds/CMakeLists.txt, into its own binary dir, from ${KAIROS_IDL_FILE};
# it must define the static library target kairos_dds_fastdds) ---
if(KAIROS_WITH_FASTDDS)
  add_subdirectory(fastdds)
endif()

add_library(kairos_dds STATIC src/factory.cpp)
target_link_libraries(kairos_dds PUBLIC kairos_dds_api ${CMAKE_DL_LIBS})
kairos_warnings(kairos_dds)
add_library(kairos::dds ALIAS kairos_dds)

# One plugin per built backend. Symbols of the static archives stay inside the
# plugin (--exclude-libs): only the two entry points of src/plugin.cpp are
# exported, so two plugins in one process (mixed runs) never interpose.
foreach(_v cyclone fastdds)
  if(TARGET kairos_dds_${_v})
    set_target_properties(kairos_dds_${_v} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    add_library(kairos-dds-${_v} MODULE src/plugin.cpp)
    target_compile_definitions(kairos-dds-${_v} PRIVATE KAIROS_DDS_PLUGIN_NS=${_v})
    target_link_libraries(kairos-dds-${_v} PRIVATE kairos_dds_${_v})
    target_link_options(kairos-dds-${_v} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
    set_target_properties(kairos-dds-${_v} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${KAIROS_DDS_PLUGIN_OUTPUT})
    kairos_warnings(kairos-dds-${_v})
    add_dependencies(kairos_dds kairos-dds-${_v})
  endif()
endforeach()

# Probe: writer/reader/liveliness/discovery helper for any type and vendor.
add_executable(kairos-dds-probe src/probe_main.cpp)
target_link_libraries(kairos-dds-probe PRIVATE kairos_dds kairos_security CLI11::CLI11)
kairos_warnings(kairos-dds-probe)
