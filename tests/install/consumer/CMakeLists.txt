# A project outside kairos that uses the installed package: find_package(kairos)
# and kairos::control, nothing from the kairos source or build tree.
cmake_minimum_required(VERSION 3.16)
project(kairos_consumer LANGUAGES CXX)
find_package(kairos 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kairos::control)
