find_package(GTest REQUIRED)
include(GoogleTest)

# Tests labelled "slow" take minutes; `ctest -LE slow` skips them.
function(advroad_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # Labels are set after discovery from the test list the discovery script leaves:
  # gtest_discover_tests(PROPERTIES LABELS "a;b") keeps only the first label
  # (CMake 3.25 writes the list unquoted into the script).
  if(T_LABELS)
    set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${script}"
      "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS [==[${T_LABELS}]==])\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
  endif()
endfunction()

# The city road's first 220 m (its first bend) as a scenario written into the build
# tree, for the gate's and the cluster's compare runs; named "city" so that the paper's
# figures for dd-adaptive at 2 s show in its tables.
function(advroad_write_city_first_bend file)
  file(WRITE ${file}
"name: city
sumo:
  net: ${ADVROAD_SUMO_NET_DIR}/city.net.xml
  routes: [${PROJECT_SOURCE_DIR}/sumo_nets/city.rou.xml]
ego:
  route: [k0, k1, k2, k3, k4, k5, k6, k7]
  vehicle: ${PROJECT_SOURCE_DIR}/config/vehicle.yaml
  plant: ${PROJECT_SOURCE_DIR}/config/plant.yaml
controller:
  long_horizon_s: 9.0
end:
  edge: k2
  pos: 30
  time_limit_s: 60
outputs:
  fcd: false
")
endfunction()

foreach(area model road safeset mpc sim plot learn nndk plugin cli gate reliability install cluster fuzz docs)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt" AND NOT area IN_LIST ADVROAD_SKIP)
    add_subdirectory(${area})
  endif()
endforeach()
