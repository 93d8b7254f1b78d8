# kairos_security: the DDS Security directory (PKI made with the openssl tool,
# governance, least-privilege permissions from topics.hpp) and the checks a
# process runs on its files (libcrypto) before it creates a participant.
find_package(OpenSSL REQUIRED)
add_library(kairos_security STATIC src/policy.cpp src/init.cpp src/check.cpp src/cli.cpp)
target_include_directories(kairos_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kairos_security PUBLIC kairos_dds PRIVATE OpenSSL::Crypto CLI11::CLI11)
target_include_directories(kairos_security PRIVATE ${PROJECT_SOURCE_DIR}/node/common/include)
kairos_warnings(kairos_security)
