# The installed package (label `install`): tests/install/run_install_test.sh
# installs this build to a temporary prefix, builds consumer/ against
# find_package(kairos), runs the installed launcher and DDS probe. About a
# minute on a loaded 2-core box (the consumer's compile and a 12 s scenario).
# One DDS domain from the suite's allocator, with a topic of its own per run.
kairos_reserve_domains(_install_domain 1)
add_test(NAME install.package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.sh ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${_install_domain})
set_tests_properties(install.package PROPERTIES LABELS install TIMEOUT 300)
