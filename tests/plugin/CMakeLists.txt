advroad_add_test(test_plugin SOURCES test_route_lanes.cpp test_scenario.cpp LIBS advroad_plugin)
target_include_directories(test_plugin PRIVATE ${PROJECT_SOURCE_DIR}/plugin)

# Integration: both scenarios headless with dd-adaptive at 2 s, through live SUMO
# traffic; then the metrics every user relies on.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)
foreach(net city country)
  add_test(NAME run.${net}.dd_adaptive
           COMMAND $<TARGET_FILE:advroad> run ${PROJECT_SOURCE_DIR}/scenarios/${net}.yaml --terminal dd-adaptive
                   --horizon-s 2 --out ${RUNS}/${net}-dd-adaptive)
  add_test(NAME run.${net}.dd_adaptive.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/${net}-dd-adaptive/metrics.json
                   completed == true road_departures == 0 collisions == 0 teleports == 0 background_vehicles > 0
                   background_max_speed_mps > 1)
  set_tests_properties(run.${net}.dd_adaptive PROPERTIES LABELS "sumo;integration" TIMEOUT 900)
  set_tests_properties(run.${net}.dd_adaptive.metrics PROPERTIES LABELS "sumo;integration" DEPENDS run.${net}.dd_adaptive)
endforeach()
