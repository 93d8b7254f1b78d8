# kairos_node_common: what every kairos process main() shares (CLI flags
# --dds/--domain, signal handling, exit codes, run-directory creation, the
# run-setup rules of the in-process runner). Not pure: signals and files.
add_library(kairos_node_common STATIC src/common.cpp)
# include/kairos/node/exit_codes.hpp is the one table of exit codes.
target_include_directories(kairos_node_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_node_common PUBLIC kairos_dds kairos_security CLI11::CLI11)
kairos_warnings(kairos_node_common)
