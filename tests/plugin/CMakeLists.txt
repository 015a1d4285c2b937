advroad_add_test(test_plugin SOURCES test_route_lanes.cpp test_scenario.cpp test_cosim.cpp test_traffic.cpp LIBS advroad_plugin)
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

# A network not authored for this project: SUMO's own "cross" game network (a
# traffic-light junction), from the Debian package. Nothing is copied; the
# scenario is written into the build tree pointing at $SUMO_HOME.
set(FOREIGN_NET "${ADVROAD_SUMO_HOME}/tools/game/cross/cross.net.xml")
if(EXISTS "${FOREIGN_NET}")
  file(WRITE ${RUNS}/foreign-cross.yaml
"name: sumo-game-cross
sumo:
  net: ${FOREIGN_NET}
ego:
  route: [1fi, 1si, 3o, 3fo]   # a right turn through the junction
controller:
  terminal: dd-adaptive
  horizon_s: 2.0
end:
  time_limit_s: 200
outputs:
  fcd: false
")
  add_test(NAME run.foreign_net.cross COMMAND $<TARGET_FILE:advroad> run ${RUNS}/foreign-cross.yaml --out ${RUNS}/foreign-cross)
  add_test(NAME run.foreign_net.cross.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/foreign-cross/metrics.json
                   completed == true road_departures == 0 distance_m > 300)
  # The same run through TraCI: an external sumo process instead of libsumo.
  add_test(NAME run.foreign_net.cross.traci
           COMMAND $<TARGET_FILE:advroad> run ${RUNS}/foreign-cross.yaml --sumo-mode traci --out ${RUNS}/foreign-cross-traci)
  set_tests_properties(run.foreign_net.cross.traci PROPERTIES LABELS "sumo;integration;traci" TIMEOUT 600)
  set_tests_properties(run.foreign_net.cross PROPERTIES LABELS "sumo;integration" TIMEOUT 600)
  set_tests_properties(run.foreign_net.cross.metrics PROPERTIES LABELS "sumo;integration" DEPENDS run.foreign_net.cross)
endif()
