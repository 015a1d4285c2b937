# The advroad command, git-style: `advroad` (main.cpp) dispatches to one program per
# subcommand, advroad-<name>, so each subcommand loads only the libraries it uses
# (`advroad --help` and `advroad kernel` load neither SUMO nor Ipopt nor OpenCV).
# Installed: bin/advroad, libexec/advroad/advroad-<name>; in the build tree they are
# all in this folder.
include(GNUInstallDirs)
set(ADVROAD_INSTALL_LIBEXECDIR "${CMAKE_INSTALL_LIBEXECDIR}/advroad")
file(RELATIVE_PATH advroad_libexec_from_bin "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBEXECDIR}/advroad")

add_library(advroad_cli_common STATIC cli_common.cpp subcommand_program.cpp)
target_include_directories(advroad_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(advroad_cli_common PUBLIC advroad_model CLI11::CLI11)
set_source_files_properties(subcommand_program.cpp PROPERTIES
  COMPILE_DEFINITIONS "ADVROAD_LIBEXEC_FROM_BIN=\"${advroad_libexec_from_bin}\"")

# advroad_subcommand(<name> [SOURCES <more files>] LIBS <libraries>): the program
# advroad-<name> from cmd_<name>.cpp (with '-' as '_'), which defines
# add_<name>_command(app, action). A new subcommand is that file and one line below.
# --as-needed: a program records only the shared libraries it calls into, not every
# one its static libraries could need.
function(advroad_subcommand name)
  cmake_parse_arguments(S "" "" "SOURCES;LIBS" ${ARGN})
  string(REPLACE "-" "_" id "${name}")
  add_executable(advroad-${name} subcommand_main.cpp cmd_${id}.cpp ${S_SOURCES})
  target_compile_definitions(advroad-${name} PRIVATE ADVROAD_ADD_COMMAND=add_${id}_command)
  target_link_libraries(advroad-${name} PRIVATE advroad_cli_common ${S_LIBS})
  target_link_options(advroad-${name} PRIVATE LINKER:--as-needed)
  install(TARGETS advroad-${name} RUNTIME DESTINATION ${ADVROAD_INSTALL_LIBEXECDIR})
  set_property(GLOBAL APPEND PROPERTY ADVROAD_SUBCOMMANDS ${name})
endfunction()

# Sources several subcommands share, compiled once: the job slicing, the worker
# processes and the outputs' provenance (compare, stress, falsify, merge), the comparison and share tables and
# the baseline rules (compare, check; test_gate).
# The source revision the outputs record (provenance.hpp): asked at every build by
# tools/docblock.py's rule; source_revision.cpp is rewritten only when it changed.
find_package(Python3 COMPONENTS Interpreter)
set(advroad_source_revision ${CMAKE_CURRENT_BINARY_DIR}/source_revision.cpp)
set(advroad_source_revision_command ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE}
    -DDOCBLOCK=${PROJECT_SOURCE_DIR}/tools/docblock.py -DOUT=${advroad_source_revision}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/source_revision.cmake)
execute_process(COMMAND ${advroad_source_revision_command})
add_custom_target(advroad_source_revision
  COMMAND ${advroad_source_revision_command}
  BYPRODUCTS ${advroad_source_revision}
  COMMENT "advroad: the source revision"
  VERBATIM)
add_library(advroad_cli_jobs STATIC shard.cpp process_pool.cpp provenance.cpp ${advroad_source_revision})
# Compiled alone, so that a new revision recompiles this one line, not a unity batch.
set_source_files_properties(${advroad_source_revision} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_dependencies(advroad_cli_jobs advroad_source_revision)
target_link_libraries(advroad_cli_jobs PUBLIC advroad_cli_common nlohmann_json::nlohmann_json fmt::fmt)
add_library(advroad_cli_tables STATIC compare_table.cpp share_table.cpp baseline.cpp)
target_include_directories(advroad_cli_tables PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(advroad_cli_tables PUBLIC advroad_sim nlohmann_json::nlohmann_json fmt::fmt)

advroad_subcommand(kernel LIBS advroad_safeset)
advroad_subcommand(plot LIBS advroad_plot nlohmann_json::nlohmann_json fmt::fmt)
advroad_subcommand(run LIBS advroad_plugin advroad_plot)
advroad_subcommand(stress LIBS advroad_cli_jobs advroad_sim fmt::fmt)
advroad_subcommand(falsify LIBS advroad_cli_jobs advroad_sim advroad_plot nlohmann_json::nlohmann_json fmt::fmt)
advroad_subcommand(compare SOURCES compare_shares.cpp LIBS advroad_cli_jobs advroad_cli_tables advroad_plugin advroad_plot
                   nlohmann_json::nlohmann_json fmt::fmt)
advroad_subcommand(check LIBS advroad_cli_tables advroad_sim nlohmann_json::nlohmann_json fmt::fmt)
advroad_subcommand(schema LIBS advroad_sim)
advroad_subcommand(merge LIBS advroad_cli_jobs nlohmann_json::nlohmann_json fmt::fmt)
advroad_subcommand(nn-certify LIBS advroad_plot advroad_mpc nlohmann_json::nlohmann_json fmt::fmt)

# advroad itself: the names and descriptions of the subcommands, asked from their
# programs at build time, and CLI11 for its --help.
get_property(advroad_subcommands GLOBAL PROPERTY ADVROAD_SUBCOMMANDS)
set(advroad_programs)
foreach(name IN LISTS advroad_subcommands)
  list(APPEND advroad_programs $<TARGET_FILE:advroad-${name}>)
endforeach()
list(TRANSFORM advroad_subcommands PREPEND advroad- OUTPUT_VARIABLE advroad_subcommand_targets)
set(advroad_table ${CMAKE_CURRENT_BINARY_DIR}/subcommands.inc)
add_custom_command(
  OUTPUT ${advroad_table}
  COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${advroad_programs}" -DOUT=${advroad_table}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/describe_subcommands.cmake
  DEPENDS ${advroad_subcommand_targets} ${CMAKE_CURRENT_SOURCE_DIR}/describe_subcommands.cmake
  COMMENT "advroad: the subcommands' descriptions"
  VERBATIM)
add_executable(advroad main.cpp ${advroad_table})
target_include_directories(advroad PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(advroad PRIVATE advroad_cli_common)
target_link_options(advroad PRIVATE LINKER:--as-needed)
# Programs that run advroad (its tests, tools/demo) get every subcommand built with it.
add_dependencies(advroad ${advroad_subcommand_targets})
install(TARGETS advroad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `advroad train` is advroad-train, built only when libtorch was found (src/learn
# builds advroad_learn); no other program links libtorch.
if(TARGET advroad_learn)
  add_executable(advroad-train train_main.cpp cmd_train.cpp)
  target_link_libraries(advroad-train PRIVATE advroad_cli_common advroad_learn fmt::fmt)
  install(TARGETS advroad-train RUNTIME DESTINATION ${ADVROAD_INSTALL_LIBEXECDIR})
endif()
