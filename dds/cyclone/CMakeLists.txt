# Cyclone DDS backend. idlc output (kairos.h/kairos.c) lands in this
# directory's binary dir only, so it never collides with fastddsgen's kairos.h.
idlc_generate(TARGET kairos_msg_cyclone FILES ${KAIROS_IDL_FILE} DEFAULT_EXTENSIBILITY final)

# Generated C compiled once, without the C++ warning set.
add_library(kairos_cyclone_types STATIC)
target_link_libraries(kairos_cyclone_types PRIVATE kairos_msg_cyclone CycloneDDS::ddsc)
set_target_properties(kairos_cyclone_types PROPERTIES POSITION_INDEPENDENT_CODE ON)  # in the plugin

add_library(kairos_dds_cyclone STATIC src/cyclone_backend.cpp)
target_include_directories(kairos_dds_cyclone PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(kairos_dds_cyclone kairos_msg_cyclone_generate)
target_link_libraries(kairos_dds_cyclone PUBLIC kairos_dds_api PRIVATE kairos_cyclone_types CycloneDDS::ddsc)
kairos_warnings(kairos_dds_cyclone)
# DDS Security plugins (Debian's libddsc0debian installs them beside libddsc,
# in a private directory): the backend loads them by absolute path.
find_path(KAIROS_CYCLONE_SECURITY_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
  NO_DEFAULT_PATH)
if(KAIROS_CYCLONE_SECURITY_DIR)
  target_compile_definitions(kairos_dds_cyclone PRIVATE KAIROS_CYCLONE_SECURITY_DIR="${KAIROS_CYCLONE_SECURITY_DIR}")
else()
  message(STATUS "Cyclone DDS Security plugins not found: --secure fails on Cyclone")
endif()

# The conversions alone (src/cyclone_convert.hpp with the idlc types), for the
# conversion test: no entity, no participant.
add_library(kairos_cyclone_convert INTERFACE)
target_include_directories(kairos_cyclone_convert INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(kairos_cyclone_convert kairos_msg_cyclone_generate)
target_link_libraries(kairos_cyclone_convert INTERFACE kairos_dds_api kairos_cyclone_types CycloneDDS::ddsc)
