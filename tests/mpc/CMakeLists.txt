advroad_add_test(test_mpc
  SOURCES test_mpc_derivatives.cpp test_terminal_recipe.cpp test_mpc_parts.cpp test_mpc_closed_loop.cpp test_mpc_config.cpp test_mpc_adaptive_kmax.cpp
          test_ipopt_clock.cpp test_ipopt_ldlt.cpp test_sparse_ldlt.cpp
  LIBS advroad_mpc
  LABELS mpc)

find_package(benchmark REQUIRED)
add_executable(bench_mpc bench_mpc.cpp)
target_link_libraries(bench_mpc PRIVATE advroad_mpc benchmark::benchmark)
target_include_directories(bench_mpc PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
