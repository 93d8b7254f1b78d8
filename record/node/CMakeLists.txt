# kairos-record: a passive DDS participant that writes every kairos topic of a
# domain into an MCAP file (kairos_mcap), as the samples arrive.
add_library(kairos_record_node STATIC src/recorder_node.cpp)
target_include_directories(kairos_record_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kairos_record_node PUBLIC kairos_mcap kairos_node_common kairos_dds PRIVATE kairos_passive_readers)
kairos_warnings(kairos_record_node)

add_executable(kairos-record src/main.cpp)
target_link_libraries(kairos-record PRIVATE kairos_record_node)
kairos_warnings(kairos-record)
