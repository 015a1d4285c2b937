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
                   background_max_speed_mps > 1 terminal_relaxed_steps >= 0 max_kmax_gap >= 0
                   candidate_infeasible_steps >= 0 solver_failure_steps >= 0)
  set_tests_properties(run.${net}.dd_adaptive PROPERTIES LABELS "sumo;integration" TIMEOUT 900)
  set_tests_properties(run.${net}.dd_adaptive.metrics PROPERTIES LABELS "sumo;integration" DEPENDS run.${net}.dd_adaptive)
endforeach()

# The ego among traffic ahead (SPEC 8.2), with dd-envelope at 2 s on the city road's
# first 220 m: a car that never exceeds 4 m/s, and a car that stops in the lane for
# 15 s. The ego follows (it takes far longer than the free road's ~22 s), keeps the
# standstill gap (3 m) and does not collide.
foreach(case slow-car stopping-car)
  add_test(NAME run.traffic.city_${case}
           COMMAND $<TARGET_FILE:advroad> run ${CMAKE_CURRENT_SOURCE_DIR}/traffic/city-${case}.yaml --out ${RUNS}/traffic-city-${case})
  add_test(NAME run.traffic.city_${case}.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/traffic-city-${case}/metrics.json
                   completed == true collisions == 0 road_departures == 0 min_gap_m >= 2.9 red_light_entries == 0
                   sim_time_s > 35)
  set_tests_properties(run.traffic.city_${case} PROPERTIES LABELS "sumo;integration;traffic" TIMEOUT 900)
  set_tests_properties(run.traffic.city_${case}.metrics PROPERTIES LABELS "sumo;integration;traffic"
                       DEPENDS run.traffic.city_${case})
endforeach()

# The leader as the plugin sees it against SUMO's own Vehicle::getLeader, on the city
# road with a SUMO-driven ego behind the bundled traffic (libsumo, its own process).
advroad_add_test(test_traffic_sumo SOURCES test_traffic_sumo.cpp LIBS advroad_plugin LABELS "sumo;traffic")
target_include_directories(test_traffic_sumo PRIVATE ${PROJECT_SOURCE_DIR}/plugin)
target_compile_definitions(test_traffic_sumo PRIVATE ADVROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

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
  # Its light re-timed (red for the ego's right turn for the first 45 s): the ego
  # arrives on red, stops at the line and turns on green (dd-envelope).
  file(WRITE ${RUNS}/foreign-cross-red.yaml
"name: sumo-game-cross-red
sumo:
  net: ${FOREIGN_NET}
  additional: [${CMAKE_CURRENT_SOURCE_DIR}/traffic/cross-red.tls.add.xml]
ego:
  route: [1fi, 1si, 3o, 3fo]
controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  time_limit_s: 200
outputs:
  fcd: false
")
  add_test(NAME run.traffic.cross_red COMMAND $<TARGET_FILE:advroad> run ${RUNS}/foreign-cross-red.yaml --out ${RUNS}/foreign-cross-red)
  add_test(NAME run.traffic.cross_red.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/foreign-cross-red/metrics.json
                   completed == true red_light_entries == 0 collisions == 0 road_departures == 0 sim_time_s > 50)
  set_tests_properties(run.traffic.cross_red PROPERTIES LABELS "sumo;integration;traffic" TIMEOUT 600)
  set_tests_properties(run.traffic.cross_red.metrics PROPERTIES LABELS "sumo;integration;traffic" DEPENDS run.traffic.cross_red)
  # The same run through TraCI: an external sumo process instead of libsumo.
  add_test(NAME run.foreign_net.cross.traci
           COMMAND $<TARGET_FILE:advroad> run ${RUNS}/foreign-cross.yaml --sumo-mode traci --out ${RUNS}/foreign-cross-traci)
  set_tests_properties(run.foreign_net.cross.traci PROPERTIES LABELS "sumo;integration;traci" TIMEOUT 600)
  set_tests_properties(run.foreign_net.cross PROPERTIES LABELS "sumo;integration" TIMEOUT 600)
  set_tests_properties(run.foreign_net.cross.metrics PROPERTIES LABELS "sumo;integration" DEPENDS run.foreign_net.cross)
endif()
