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

# tools/test builds with CMAKE_UNITY_BUILD=ON (a clean build in about a third less CPU time):
# each batch of a target's sources is one compiler run. So two sources of one
# target must not define the same name in an anonymous namespace.
set(CMAKE_UNITY_BUILD_BATCH_SIZE 16 CACHE STRING "Sources per unity batch")
if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC takes a source the batch includes for a header, and so warns of every class
  # that derives from a type of that source's anonymous namespace (test fixtures).
  add_compile_options(-Wno-subobject-linkage)
endif()

# AddressSanitizer + UBSan for everything built here (tools/test --sanitize). Any
# finding aborts the program, so a test with undefined behaviour fails.
# float-cast-overflow is named because GCC's "undefined" leaves it out. Libraries
# from Debian (SUMO, Ipopt, OpenCV, yaml-cpp) are not instrumented; the run-time
# options and the few leak suppressions they need are in tests/sanitizers/.
option(ADVROAD_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(ADVROAD_SANITIZE)
  set(ADVROAD_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
  add_compile_options(${ADVROAD_SANITIZER_FLAGS} -fno-omit-frame-pointer)
  add_link_options(${ADVROAD_SANITIZER_FLAGS})
endif()

# ThreadSanitizer for the threaded parts (tools/test --thread-sanitize): the fleet's
# solve pool and what each of its solves keeps per Ipopt application (tag counter,
# LDL^T state, clock), and the kernel solver's OpenMP loops. Clang only: its OpenMP
# run time, LLVM's libomp, loads Archer (libarcher.so), which tells TSan how OpenMP's
# barriers and reductions order the threads; under GCC's libgomp, which has no such
# tool, every barrier would look like a race.
# Exclusive with ADVROAD_SANITIZE (TSan cannot run beside ASan). Run-time options
# and the suppressions for the uninstrumented Debian libraries: tests/sanitizers/.
option(ADVROAD_TSAN "Build with ThreadSanitizer (clang)" OFF)
if(ADVROAD_TSAN)
  if(ADVROAD_SANITIZE)
    message(FATAL_ERROR "ADVROAD_TSAN and ADVROAD_SANITIZE exclude each other (ThreadSanitizer cannot run beside AddressSanitizer)")
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ADVROAD_TSAN needs clang (CMAKE_CXX_COMPILER=clang++); the compiler is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# libFuzzer targets (tests/fuzz/): clang only, on by default with clang. They
# compile their own coverage-instrumented copies of the libraries they fuzz, so
# the ordinary libraries and tests of the same build stay uninstrumented.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(advroad_fuzz_default ON)
else()
  set(advroad_fuzz_default OFF)
endif()
option(ADVROAD_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" ${advroad_fuzz_default})
if(ADVROAD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ADVROAD_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++); the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
set(ADVROAD_FUZZ_SECONDS 20 CACHE STRING "How long ctest runs each fuzzer (-max_total_time)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
# The falsifier's derivative-free global search (Debian libnlopt-cxx-dev).
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)

# Installed: bin/advroad, libexec/advroad/ (the subcommands' programs) and the data
# folder share/advroad/ (config, models, scenarios, sumo_nets), which the programs find
# relative to themselves (src/model/data_dir.hpp; ADVROAD_DATA_DIR overrides it).
include(GNUInstallDirs)
set(ADVROAD_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/advroad")
set(ADVROAD_INSTALL_FULL_DATADIR "${CMAKE_INSTALL_FULL_DATADIR}/advroad")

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
  if(ADVROAD_SANITIZE)
    include(tests/sanitizers/sanitizers.cmake)
  endif()
  if(ADVROAD_TSAN)
    include(tests/sanitizers/tsan.cmake)
  endif()
endif()

include(cmake/package.cmake)
