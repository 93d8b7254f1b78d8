# kairos_mcap: streaming indexed MCAP writer (writer.hpp, crc32.hpp), the
# streaming reader (reader.hpp) and the
# kairos message types as CDR channels with omgidl schemas (kairos_cdr.hpp,
# read back by kairos_cdr_read.hpp),
# and the Foxglove 3-D and Plot channels (foxglove.hpp, foxglove_view.hpp).
# No DDS, no threads; compression from Debian's liblz4-dev and libzstd-dev.
find_package(PkgConfig REQUIRED)
pkg_check_modules(KAIROS_LZ4 REQUIRED IMPORTED_TARGET GLOBAL liblz4)
pkg_check_modules(KAIROS_ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)

# The IDL text is compiled in, so schemas always match the wire contract.
set(_kairos_idl ${PROJECT_SOURCE_DIR}/idl/kairos.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_kairos_idl})
file(READ ${_kairos_idl} KAIROS_IDL_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/kairos_idl.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/kairos_idl.cpp @ONLY)

add_library(kairos_mcap STATIC
  src/crc32.cpp
  src/writer.cpp
  src/reader.cpp
  src/kairos_cdr.cpp
  src/kairos_cdr_read.cpp
  src/kairos_recording.cpp
  src/foxglove.cpp
  src/foxglove_view.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/kairos_idl.cpp)
target_include_directories(kairos_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_mcap PUBLIC kairos_dds_api PRIVATE PkgConfig::KAIROS_LZ4 PkgConfig::KAIROS_ZSTD)
kairos_warnings(kairos_mcap)
