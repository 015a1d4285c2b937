add_library(advroad_model vehicle.cpp config.cpp data_dir.cpp)
target_include_directories(advroad_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(advroad_model PUBLIC yaml-cpp Eigen3::Eigen)
# data_dir.cpp: this build's trees, and the data folder relative to the installed programs.
file(RELATIVE_PATH advroad_data_from_bin "${CMAKE_INSTALL_FULL_BINDIR}" "${ADVROAD_INSTALL_FULL_DATADIR}")
file(RELATIVE_PATH advroad_data_from_libexec "${CMAKE_INSTALL_FULL_LIBEXECDIR}/advroad" "${ADVROAD_INSTALL_FULL_DATADIR}")
set_source_files_properties(data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "ADVROAD_SOURCE_TREE=\"${PROJECT_SOURCE_DIR}\";ADVROAD_BUILD_TREE=\"${PROJECT_BINARY_DIR}\";ADVROAD_DATA_FROM_BIN=\"${advroad_data_from_bin}\";ADVROAD_DATA_FROM_LIBEXEC=\"${advroad_data_from_libexec}\"")
