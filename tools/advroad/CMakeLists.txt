add_executable(advroad main.cpp)
target_link_libraries(advroad PRIVATE advroad_safeset CLI11::CLI11 nlohmann_json::nlohmann_json)
