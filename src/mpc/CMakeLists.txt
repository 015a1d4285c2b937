add_library(advroad_mpc mpc_config.cpp nlp.cpp controller.cpp adaptive_kmax.cpp lookahead.cpp admissible.cpp nndk_terminal.cpp sparse_ldlt.cpp ipopt_ldlt_binding.cpp)
target_compile_definitions(advroad_mpc PRIVATE ADVROAD_CONFIG_DIR="${ADVROAD_CONFIG_DIR}")
target_link_libraries(advroad_mpc PUBLIC advroad_safeset PkgConfig::IPOPT)
target_link_libraries(advroad_mpc PRIVATE ${CMAKE_DL_LIBS})
