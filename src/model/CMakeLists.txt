add_library(advroad_model vehicle.cpp config.cpp)
target_include_directories(advroad_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(advroad_model PRIVATE ADVROAD_CONFIG_DIR="${ADVROAD_CONFIG_DIR}")
target_link_libraries(advroad_model PUBLIC yaml-cpp Eigen3::Eigen)
