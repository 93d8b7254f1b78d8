# Test tree: unit/ (pure code), dds/ (per vendor and cross-vendor),
# system/ (processes), distributed/ (network namespaces). Each folder owns its
# CMakeLists and labels its tests.
foreach(dir unit inprocess dds system distributed bench record)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
