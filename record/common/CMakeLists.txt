# The readers both passive participants (kairos-record, kairos-foxglove) hold:
# header-only (include/kairos/passive/subscriptions.hpp).
add_library(kairos_passive_readers INTERFACE)
target_include_directories(kairos_passive_readers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_passive_readers INTERFACE kairos_dds)
