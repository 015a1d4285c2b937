# What the dispatcher loads: `advroad --help` and `advroad kernel` do not load SUMO,
# Ipopt or OpenCV (the start-up every subcommand pays; bench_startup.sh here times it).
add_test(NAME startup.libraries
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_loaded_libraries.sh $<TARGET_FILE:advroad>)
set_tests_properties(startup.libraries PROPERTIES LABELS "cli")

# The installed tree (cmake --install into a scratch prefix): the installed advroad
# runs from another folder with its data found relative to itself, and
# ADVROAD_DATA_DIR overrides that. Needs the whole build (the install step installs
# every program and the SUMO networks).
if(NOT DEFINED ADVROAD_SUMO_NET_DIR)
  return()  # no netconvert: no nets to install or to run a scenario on
endif()

# The lookup itself, from the build tree (the source tree's data, the built nets).
advroad_add_test(test_data_dir SOURCES test_data_dir.cpp LIBS advroad_model LABELS install)
target_compile_definitions(test_data_dir PRIVATE ADVROAD_TEST_SOURCE_TREE="${PROJECT_SOURCE_DIR}"
                                                 ADVROAD_TEST_BUILD_TREE="${PROJECT_BINARY_DIR}")

set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME install.tree
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${WORK}/tree)
set_tests_properties(install.tree PROPERTIES LABELS "install;cli" ENVIRONMENT_MODIFICATION "ADVROAD_DATA_DIR=unset:")

# The Debian package (cpack -G DEB into a scratch folder, from the same build): its
# name, Depends against what the programs link, its files, and the unpacked advroad
# run like the installed one.
add_test(NAME install.package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh ${CMAKE_CPACK_COMMAND} ${PROJECT_BINARY_DIR} ${WORK}/package
                 ${PROJECT_VERSION})
set_tests_properties(install.package PROPERTIES LABELS "install;cli" ENVIRONMENT_MODIFICATION "ADVROAD_DATA_DIR=unset:")
