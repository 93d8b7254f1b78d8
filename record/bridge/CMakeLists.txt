# kairos-foxglove: the live kairos DDS topics on a Foxglove WebSocket server
# (foxglove.websocket.v1), on Boost.Beast/Asio (Debian's libboost-dev,
# header-only) with the channels of kairos_mcap.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

add_library(kairos_foxglove_bridge STATIC src/foxglove_server.cpp src/bridge.cpp)
target_include_directories(kairos_foxglove_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kairos_foxglove_bridge
  PUBLIC kairos_dds kairos_node_common
  PRIVATE kairos_passive_readers kairos_mcap Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
kairos_warnings(kairos_foxglove_bridge)

add_executable(kairos-foxglove src/main.cpp)
target_link_libraries(kairos-foxglove PRIVATE kairos_foxglove_bridge)
kairos_warnings(kairos-foxglove)
