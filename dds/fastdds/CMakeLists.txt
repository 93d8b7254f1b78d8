# Fast DDS backend: library kairos_dds_fastdds (namespace kairos::dds::fastdds).
# fastddsgen runs once per IDL change (one custom command, shared by every
# target) into ${CMAKE_CURRENT_BINARY_DIR}/gen, which only this backend puts on
# its include path (Cyclone's idlc also emits a kairos.h).
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(KAIROS_FASTDDSGEN NAMES fastddsgen)
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND OR NOT KAIROS_FASTDDSGEN)
  message(STATUS "kairos: Fast DDS (fastrtps, fastcdr, fastddsgen) not found, backend disabled")
  return()
endif()
if(NOT KAIROS_IDL_FILE)
  set(KAIROS_IDL_FILE ${PROJECT_SOURCE_DIR}/idl/kairos.idl)
endif()

set(KAIROS_FASTDDS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(KAIROS_FASTDDS_GEN_SOURCES
  ${KAIROS_FASTDDS_GEN_DIR}/kairos.cxx
  ${KAIROS_FASTDDS_GEN_DIR}/kairosPubSubTypes.cxx)
set(KAIROS_FASTDDS_GEN_HEADERS
  ${KAIROS_FASTDDS_GEN_DIR}/kairos.h
  ${KAIROS_FASTDDS_GEN_DIR}/kairosPubSubTypes.h)
add_custom_command(
  OUTPUT ${KAIROS_FASTDDS_GEN_SOURCES} ${KAIROS_FASTDDS_GEN_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${KAIROS_FASTDDS_GEN_DIR}
  COMMAND ${KAIROS_FASTDDSGEN} -replace -d ${KAIROS_FASTDDS_GEN_DIR} ${KAIROS_IDL_FILE}
  DEPENDS ${KAIROS_IDL_FILE}
  COMMENT "fastddsgen: generating Fast DDS types from kairos.idl"
  VERBATIM)
add_custom_target(kairos_fastdds_generate DEPENDS ${KAIROS_FASTDDS_GEN_SOURCES} ${KAIROS_FASTDDS_GEN_HEADERS})

# Generated code, compiled once without the project's warning set.
add_library(kairos_fastdds_types STATIC ${KAIROS_FASTDDS_GEN_SOURCES})
add_dependencies(kairos_fastdds_types kairos_fastdds_generate)
target_include_directories(kairos_fastdds_types PUBLIC ${KAIROS_FASTDDS_GEN_DIR})
target_compile_options(kairos_fastdds_types PRIVATE -w)
target_link_libraries(kairos_fastdds_types PUBLIC fastrtps fastcdr)
set_target_properties(kairos_fastdds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)  # in the plugin

add_library(kairos_dds_fastdds STATIC
  src/fastdds_backend.cpp
  src/fastdds_qos.cpp)
add_dependencies(kairos_dds_fastdds kairos_fastdds_generate)
target_link_libraries(kairos_dds_fastdds PUBLIC kairos_dds_api PRIVATE kairos_fastdds_types fastrtps fastcdr)
kairos_warnings(kairos_dds_fastdds)
# Fast DDS headers trip the strict warning set; treat them as system headers.
get_target_property(_kairos_fastrtps_inc fastrtps INTERFACE_INCLUDE_DIRECTORIES)
if(_kairos_fastrtps_inc)
  target_include_directories(kairos_dds_fastdds SYSTEM PRIVATE ${_kairos_fastrtps_inc})
endif()
target_include_directories(kairos_dds_fastdds SYSTEM PRIVATE ${KAIROS_FASTDDS_GEN_DIR})

# The conversions alone (src/fastdds_convert.hpp with the fastddsgen types),
# for the conversion test: no entity, no participant.
add_library(kairos_fastdds_convert INTERFACE)
target_include_directories(kairos_fastdds_convert INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(kairos_fastdds_convert SYSTEM INTERFACE ${KAIROS_FASTDDS_GEN_DIR})
add_dependencies(kairos_fastdds_convert kairos_fastdds_generate)
target_link_libraries(kairos_fastdds_convert INTERFACE kairos_dds_api kairos_fastdds_types fastrtps fastcdr)
