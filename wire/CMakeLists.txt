# kairos_wire: exact conversions between the wire structs (kairos::dds::msg)
# and the core / plan types. Pure apart from the plain msg structs: no DDS
# entities, clocks, threads or I/O. Every double is copied, never recomputed,
# so a state or a plan crosses the wire bit for bit.
add_library(kairos_wire STATIC src/wire.cpp)
target_include_directories(kairos_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Only the header-only msg structs of the DDS API (messages.hpp, kairos_dds_msg);
# the operator== helpers live in kairos_dds_api, which tests link themselves.
target_link_libraries(kairos_wire PUBLIC kairos_core kairos_plan kairos_dds_msg)
kairos_warnings(kairos_wire)
