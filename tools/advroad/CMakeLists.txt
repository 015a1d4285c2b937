add_executable(advroad main.cpp cmd_kernel.cpp)
target_link_libraries(advroad PRIVATE advroad_safeset CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(advroad PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
