find_package(GTest REQUIRED)
include(GoogleTest)

# Tests labelled "slow" take minutes; `ctest -LE slow` skips them.
function(advroad_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

foreach(area model road safeset mpc sim plot learn nndk plugin cli gate reliability install cluster fuzz)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt" AND NOT area IN_LIST ADVROAD_SKIP)
    add_subdirectory(${area})
  endif()
endforeach()
