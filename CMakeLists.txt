cmake_minimum_required(VERSION 3.20)
project(advroad VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The kernel algorithm must reproduce the naive sweep bit for bit: no fast-math and
# no FMA contraction anywhere (the successor is computed with plain IEEE operations).
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)

option(ADVROAD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(ADVROAD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)

# Where the default configuration files live, compiled in so the CLI finds them
# from any working directory; every tool still takes an explicit file.
set(ADVROAD_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config")

add_subdirectory(src)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/sumo_nets/CMakeLists.txt" AND NOT "sumo_nets" IN_LIST ADVROAD_SKIP)
  add_subdirectory(sumo_nets)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/plugin/CMakeLists.txt")
  add_subdirectory(plugin)
endif()
add_subdirectory(tools/advroad)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
