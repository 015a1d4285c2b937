add_library(advroad_safeset discriminating_domain.cpp kernel_grid.cpp kernel_solver.cpp kernel_properties.cpp kernel_io.cpp kernel_cache.cpp nn_kernel.cpp
  nn_certify.cpp)
target_link_libraries(advroad_safeset PUBLIC advroad_model PRIVATE OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json fmt::fmt)
