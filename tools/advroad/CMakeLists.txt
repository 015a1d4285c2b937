add_library(advroad_cli_common STATIC cli_common.cpp)
target_include_directories(advroad_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(advroad_cli_common PUBLIC advroad_model CLI11::CLI11)

add_executable(advroad main.cpp cmd_kernel.cpp cmd_run.cpp cmd_stress.cpp cmd_plot.cpp
  cmd_compare.cpp cmd_check.cpp cmd_schema.cpp cmd_nn_certify.cpp process_pool.cpp)
target_link_libraries(advroad PRIVATE advroad_cli_common advroad_safeset advroad_plugin advroad_plot nlohmann_json::nlohmann_json
  fmt::fmt)

# `advroad train` is advroad-train, built only when libtorch was found (src/learn
# builds advroad_learn); advroad itself never links libtorch.
if(TARGET advroad_learn)
  add_executable(advroad-train train_main.cpp cmd_train.cpp)
  target_link_libraries(advroad-train PRIVATE advroad_cli_common advroad_learn fmt::fmt)
endif()

# advroad compare and check: the table and the baseline rules (unit-tested in tests/gate).
target_sources(advroad PRIVATE compare_table.cpp baseline.cpp)
