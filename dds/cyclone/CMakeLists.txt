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

# The conversions alone (src/cyclone_convert.hpp with the idlc types), for the
# conversion test: no entity, no participant.
add_library(kairos_cyclone_convert INTERFACE)
target_include_directories(kairos_cyclone_convert INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(kairos_cyclone_convert kairos_msg_cyclone_generate)
target_link_libraries(kairos_cyclone_convert INTERFACE kairos_dds_api kairos_cyclone_types CycloneDDS::ddsc)
