# Install and export rules (included last by the top CMakeLists.txt, so every
# target exists). `cmake --install build --prefix P` gives
#   P/bin/                kairos, kairos-sim, kairos-agent, kairos-planner, kairos-record, kairos-foxglove, kairos-dds-probe
#   P/<libdir>/kairos/    the DDS plugins (libkairos-dds-<vendor>.so)
#   P/<libdir>/           the pure libraries (static) and cmake/kairos/ (find_package(kairos))
#   P/include/kairos/     their headers: core, control, plan, dynamics
#   P/share/kairos/       plot_run.py and scenarios/
# Executables find the plugins and the data relative to themselves
# (KAIROS_DDS_PLUGIN_RELDIR, KAIROS_DATA_RELDIR), and the build tree has the
# same shape (build/bin, build/lib/kairos, build/share/kairos), so neither has
# a build or source path compiled in.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(KAIROS_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/kairos)
set(KAIROS_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/kairos)
set(KAIROS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/kairos)

# Relative paths bin -> plugins and bin -> data, as installed.
file(RELATIVE_PATH _kairos_plugin_rel ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/kairos)
file(RELATIVE_PATH _kairos_data_rel ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/kairos)
if(TARGET kairos_dds)
  target_compile_definitions(kairos_dds PRIVATE KAIROS_DDS_PLUGIN_RELDIR="${_kairos_plugin_rel}")
endif()
target_compile_definitions(kairos_node_common PRIVATE KAIROS_DATA_RELDIR="${_kairos_data_rel}")

# The data in the build tree, where build/bin/<exe> looks for it.
get_filename_component(KAIROS_BUILD_DATADIR ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${_kairos_data_rel} ABSOLUTE)
configure_file(${PROJECT_SOURCE_DIR}/tools/plot_run.py ${KAIROS_BUILD_DATADIR}/plot_run.py COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/tools/plot_sweep.py ${KAIROS_BUILD_DATADIR}/plot_sweep.py COPYONLY)

# --- executables, plugins, data ---------------------------------------------
foreach(_t kairos kairos-sim kairos-agent kairos-planner kairos-record kairos-foxglove kairos-dds-probe)
  if(TARGET ${_t})
    install(TARGETS ${_t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
foreach(_v cyclone fastdds)
  if(TARGET kairos-dds-${_v})
    install(TARGETS kairos-dds-${_v} LIBRARY DESTINATION ${KAIROS_INSTALL_PLUGINDIR})
  endif()
endforeach()
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_run.py ${PROJECT_SOURCE_DIR}/tools/plot_sweep.py DESTINATION ${KAIROS_INSTALL_DATADIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${KAIROS_INSTALL_DATADIR}/scenarios
        FILES_MATCHING PATTERN "*.yaml")

# --- the pure libraries, for find_package(kairos) -----------------------------
# kairos::core, kairos::control, kairos::plan, kairos::dynamics: Eigen only, no
# DDS, clocks, threads or I/O.
set(_kairos_exported kairos_core kairos_control kairos_plan kairos_dynamics)
foreach(_t IN LISTS _kairos_exported)
  string(REPLACE "kairos_" "" _name ${_t})
  set_target_properties(${_t} PROPERTIES EXPORT_NAME ${_name})
endforeach()
install(TARGETS ${_kairos_exported} EXPORT kairosTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(_inc core/include agent/control/include planner/plan/include sim/dynamics/include)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_inc}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT kairosTargets NAMESPACE kairos:: DESTINATION ${KAIROS_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/kairosConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/kairosConfig.cmake INSTALL_DESTINATION ${KAIROS_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/kairosConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/kairosConfig.cmake ${PROJECT_BINARY_DIR}/cmake/kairosConfigVersion.cmake
        DESTINATION ${KAIROS_INSTALL_CMAKEDIR})
