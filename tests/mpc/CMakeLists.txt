advroad_add_test(test_mpc
  SOURCES test_mpc_derivatives.cpp test_terminal_recipe.cpp test_mpc_parts.cpp test_mpc_closed_loop.cpp test_mpc_config.cpp test_mpc_adaptive_kmax.cpp test_braking_envelope.cpp test_envelope_nlp.cpp test_envelope_inner.cpp test_envelope_closed_loop.cpp test_candidate_check.cpp
          test_ipopt_clock.cpp test_ipopt_ldlt.cpp test_sparse_ldlt.cpp test_mpc_threads.cpp
  LIBS advroad_mpc
  LABELS mpc)

# The interposition where it cannot take: built into a module that the test loads with
# dlopen(RTLD_LOCAL); the test executable links libipopt but not advroad_mpc.
add_library(ipopt_unbound_module MODULE ipopt_unbound_module.cpp ${PROJECT_SOURCE_DIR}/src/mpc/ipopt_interposition.cpp
                                        ${PROJECT_SOURCE_DIR}/src/mpc/sparse_ldlt.cpp)
target_include_directories(ipopt_unbound_module PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ipopt_unbound_module PRIVATE PkgConfig::IPOPT Eigen3::Eigen)
advroad_add_test(test_ipopt_unbound SOURCES test_ipopt_unbound.cpp LIBS PkgConfig::IPOPT ${CMAKE_DL_LIBS} LABELS mpc)
target_compile_definitions(test_ipopt_unbound PRIVATE ADVROAD_UNBOUND_MODULE="$<TARGET_FILE:ipopt_unbound_module>")
add_dependencies(test_ipopt_unbound ipopt_unbound_module)

find_package(benchmark REQUIRED)
add_executable(bench_mpc bench_mpc.cpp)
target_link_libraries(bench_mpc PRIVATE advroad_mpc benchmark::benchmark)
target_include_directories(bench_mpc PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
