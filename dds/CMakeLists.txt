# kairos DDS layer.
#   kairos_dds_api      vendor-neutral headers + code (messages, vendor/QoS tables, patterns)
#   kairos_dds_cyclone  Cyclone DDS backend (dds/cyclone), links kairos_dds_api
#   kairos_dds_fastdds  Fast DDS backend (dds/fastdds), links kairos_dds_api
#   kairos_dds          the factory make_participant()/available_vendors(); links every
#                       backend that was built. Nodes link only kairos_dds.
get_filename_component(_kairos_idl ${CMAKE_CURRENT_SOURCE_DIR}/../idl/kairos.idl ABSOLUTE)
set(KAIROS_IDL_FILE ${_kairos_idl} CACHE INTERNAL "kairos wire contract")

add_library(kairos_dds_api STATIC
  src/vendor.cpp
  src/messages.cpp
  src/pattern.cpp)
target_include_directories(kairos_dds_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_dds_api PUBLIC Threads::Threads)
kairos_warnings(kairos_dds_api)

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
if(KAIROS_WITH_FASTDDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fastdds/CMakeLists.txt)
  add_subdirectory(fastdds)
endif()

add_library(kairos_dds STATIC src/factory.cpp)
target_link_libraries(kairos_dds PUBLIC kairos_dds_api)
kairos_warnings(kairos_dds)
if(TARGET kairos_dds_cyclone)
  target_link_libraries(kairos_dds PRIVATE kairos_dds_cyclone)
  target_compile_definitions(kairos_dds PRIVATE KAIROS_DDS_HAVE_CYCLONE=1)
endif()
if(TARGET kairos_dds_fastdds)
  target_link_libraries(kairos_dds PRIVATE kairos_dds_fastdds)
  target_compile_definitions(kairos_dds PRIVATE KAIROS_DDS_HAVE_FASTDDS=1)
endif()
add_library(kairos::dds ALIAS kairos_dds)

# Probe: writer/reader/liveliness/discovery helper for any type and vendor.
add_executable(kairos-dds-probe src/probe_main.cpp)
target_link_libraries(kairos-dds-probe PRIVATE kairos_dds CLI11::CLI11)
kairos_warnings(kairos-dds-probe)
