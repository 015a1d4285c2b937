advroad_add_test(test_plugin SOURCES test_route_lanes.cpp test_tight_bend.cpp test_lane_change.cpp test_scenario.cpp test_cosim.cpp test_traffic.cpp test_yield.cpp
                 test_ego_vehicle.cpp test_internal_lane_hold.cpp test_hidden_internal_lanes.cpp test_ssm_summary.cpp test_fleet.cpp test_junction_obstacle.cpp LIBS advroad_plugin)
target_include_directories(test_plugin PRIVATE ${PROJECT_SOURCE_DIR}/plugin)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 warns of an overlapping memcpy in std::string's assignment of a short
  # literal once enough of a batch is inlined (GCC bug 105329), in code without one.
  target_compile_options(test_plugin PRIVATE -Wno-restrict)
endif()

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

# A car cutting in 12 m ahead of the ego at 12.7 m/s (outside the guarantee): counted,
# the ego brakes as hard as U(v) allows, does not collide, and completes; SUMO's SSM
# device of the ego logs the encounter.
add_test(NAME run.traffic.city_cut-in
         COMMAND $<TARGET_FILE:advroad> run ${CMAKE_CURRENT_SOURCE_DIR}/traffic/city-cut-in.yaml --out ${RUNS}/traffic-city-cut-in)
add_test(NAME run.traffic.city_cut-in.metrics
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/traffic-city-cut-in/metrics.json
                 completed == true collisions == 0 other_collisions == 0 road_departures == 0 cut_ins == 1
                 red_light_entries == 0 min_gap_m > 1 ssm_conflicts >= 1)
set_tests_properties(run.traffic.city_cut-in PROPERTIES LABELS "sumo;integration;traffic" TIMEOUT 900)
set_tests_properties(run.traffic.city_cut-in.metrics PROPERTIES LABELS "sumo;integration;traffic"
                     DEPENDS run.traffic.city_cut-in)

# The bundled traffic scenario (scenarios/city-traffic.yaml, dd-envelope at 2 s): the
# city with a light at its side-road junction, red for the ego until 45 s, a car that
# stops in the lane, a leader that brakes at its emergency deceleration (9 m/s^2).
add_test(NAME run.traffic.city_traffic_scenario
         COMMAND $<TARGET_FILE:advroad> run ${PROJECT_SOURCE_DIR}/scenarios/city-traffic.yaml --out ${RUNS}/city-traffic)
add_test(NAME run.traffic.city_traffic_scenario.metrics
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/city-traffic/metrics.json
                 completed == true collisions == 0 red_light_entries == 0 road_departures == 0 teleports == 0
                 min_gap_m >= 2.9 background_vehicles > 0)
set_tests_properties(run.traffic.city_traffic_scenario PROPERTIES LABELS "sumo;integration;traffic;scenario" TIMEOUT 900)
set_tests_properties(run.traffic.city_traffic_scenario.metrics PROPERTIES LABELS "sumo;integration;traffic;scenario"
                     DEPENDS run.traffic.city_traffic_scenario)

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
  # Re-timed to turn yellow when the ego is too close to stop: it goes through on
  # yellow, and enters no red. The timing is the lane centre's (the band reference
  # of SPEC 8.4 changes the arrival time at the light).
  file(WRITE ${RUNS}/foreign-cross-yellow.yaml
"name: sumo-game-cross-yellow
sumo:
  net: ${FOREIGN_NET}
  additional: [${CMAKE_CURRENT_SOURCE_DIR}/traffic/cross-yellow.tls.add.xml]
ego:
  route: [1fi, 1si, 3o, 3fo]
road:
  e_max_m: 0.0
controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  time_limit_s: 200
outputs:
  fcd: false
")
  add_test(NAME run.traffic.cross_yellow COMMAND $<TARGET_FILE:advroad> run ${RUNS}/foreign-cross-yellow.yaml --out ${RUNS}/foreign-cross-yellow)
  add_test(NAME run.traffic.cross_yellow.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/foreign-cross-yellow/metrics.json
                   completed == true yellow_entries == 1 red_light_entries == 0 collisions == 0 road_departures == 0)
  set_tests_properties(run.traffic.cross_yellow PROPERTIES LABELS "sumo;integration;traffic" TIMEOUT 600)
  set_tests_properties(run.traffic.cross_yellow.metrics PROPERTIES LABELS "sumo;integration;traffic" DEPENDS run.traffic.cross_yellow)
  # The same run through TraCI: an external sumo process instead of libsumo.
  add_test(NAME run.foreign_net.cross.traci
           COMMAND $<TARGET_FILE:advroad> run ${RUNS}/foreign-cross.yaml --sumo-mode traci --out ${RUNS}/foreign-cross-traci)
  set_tests_properties(run.foreign_net.cross.traci PROPERTIES LABELS "sumo;integration;traci" TIMEOUT 600)
  set_tests_properties(run.foreign_net.cross PROPERTIES LABELS "sumo;integration" TIMEOUT 600)
  set_tests_properties(run.foreign_net.cross.metrics PROPERTIES LABELS "sumo;integration" DEPENDS run.foreign_net.cross)
endif()

# SUMO's "square" game network with its own traffic (tools/game/square, its
# square.rou.xml: flows with random turns and emergency vehicles). The ego from A0B0
# through B0 (a left turn) and straight through B1 to 30 m into B1top1 (228 m,
# dd-envelope at 2 s). At B1 a car from the ego's lane waits inside the junction to
# turn left (on :B1_10_0, then :B1_20_0), its rear over the ego's straight internal
# lane :B1_9_0: no route lane of the ego's holds it, and the ego ran into it until
# such cars were obstacles (junction_obstacle.hpp).
set(SQUARE "${ADVROAD_SUMO_HOME}/tools/game/square")
if(EXISTS "${SQUARE}/square.net.xml" AND EXISTS "${SQUARE}/square.rou.xml")
  file(WRITE ${RUNS}/square-junction.yaml
"name: sumo-game-square
sumo:
  net: ${SQUARE}/square.net.xml
  routes: [${SQUARE}/square.rou.xml]
ego:
  from: A0B0
  to: B1top1
controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  edge: B1top1
  pos: 30
  time_limit_s: 150
outputs:
  fcd: false
")
  add_test(NAME run.traffic.square_junction COMMAND $<TARGET_FILE:advroad> run ${RUNS}/square-junction.yaml --out ${RUNS}/square-junction)
  add_test(NAME run.traffic.square_junction.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/square-junction/metrics.json
                   completed == true collisions == 0 road_departures == 0 teleports == 0 red_light_entries == 0 distance_m > 220)
  set_tests_properties(run.traffic.square_junction PROPERTIES LABELS "sumo;integration;traffic" TIMEOUT 600)
  set_tests_properties(run.traffic.square_junction.metrics PROPERTIES LABELS "sumo;integration;traffic"
                       DEPENDS run.traffic.square_junction)
endif()

# The ego's vehicle class, vType and routing (issue #18).
set(EXPECT_BAD ${PROJECT_SOURCE_DIR}/tests/reliability/expect_bad_input.sh)
set(ROUTING ${RUNS}/routing)
# routing_scenario(NAME NET EGO-LINE... [END END-LINE...]): a scenario NAME.yaml in the
# build tree on network NET (with the routing folder's vTypes), the ego's and the
# end's keys given line by line.
function(routing_scenario name net)
  cmake_parse_arguments(R "" "" "END" ${ARGN})
  if(NOT R_END MATCHES "time_limit_s")
    list(APPEND R_END "time_limit_s: 120")
  endif()
  string(REPLACE ";" "\n  " ego "${R_UNPARSED_ARGUMENTS}")
  string(REPLACE ";" "\n  " end "${R_END}")
  file(WRITE ${ROUTING}/${name}.yaml
"name: ${name}
sumo:
  net: ${net}
  routes: [${CMAKE_CURRENT_SOURCE_DIR}/routing/buslane.types.xml]
ego:
  ${ego}
end:
  ${end}
outputs:
  fcd: false
")
endfunction()
# routing_bad(NAME PATTERN): advroad run on NAME.yaml exits 2 with a one-line message
# matching PATTERN and writes nothing.
function(routing_bad name pattern)
  add_test(NAME bad_input.routing.${name}
           COMMAND ${EXPECT_BAD} ${ROUTING}/bad/${name} 2 "${pattern}" -- $<TARGET_FILE:advroad> run ${ROUTING}/${name}.yaml --out out)
  set_tests_properties(bad_input.routing.${name} PROPERTIES LABELS "sumo;bad_input;routing" ${ARGN})
endfunction()
# routing_run(TEST SCENARIO CHECK [TIMEOUT SECONDS] [PROPERTIES ...]): run.routing.TEST
# runs advroad on SCENARIO.yaml into SCENARIO/, run.routing.TEST.checks then runs CHECK,
# a shell command line (quote its '>': unquoted, the shell reads a redirection).
function(routing_run test scenario check)
  cmake_parse_arguments(R "" "TIMEOUT" "PROPERTIES" ${ARGN})
  if(NOT R_TIMEOUT)
    set(R_TIMEOUT 600)
  endif()
  add_test(NAME run.routing.${test} COMMAND $<TARGET_FILE:advroad> run ${ROUTING}/${scenario}.yaml --out ${ROUTING}/${scenario})
  add_test(NAME run.routing.${test}.checks COMMAND sh -c "${check}")
  set_tests_properties(run.routing.${test} PROPERTIES LABELS "sumo;integration;routing" TIMEOUT ${R_TIMEOUT} ${R_PROPERTIES})
  set_tests_properties(run.routing.${test}.checks PROPERTIES LABELS "sumo;integration;routing" DEPENDS run.routing.${test})
endfunction()
set(CHECK_METRICS "${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py")

# SUMO's own grid6 game network, routed by SUMO from its left feeder road to its
# right one (the route duarouter finds, docs/networks.md), driven to the grid.
set(GRID6 "${ADVROAD_SUMO_HOME}/tools/game/grid6/grid6.net.xml")
if(EXISTS "${GRID6}")
  routing_scenario(grid6-routed ${GRID6} "from: left_in" "to: right_out" END "edge: 0/0to1/0")
  routing_run(grid6_from_to grid6-routed "${CHECK_METRICS} ${ROUTING}/grid6-routed/metrics.json completed == true road_departures == 0 distance_m '>' 200 && grep -q ',gneE16_0' ${ROUTING}/grid6-routed/log.csv && grep -q ',0/0to1/0_0' ${ROUTING}/grid6-routed/log.csv")
  routing_scenario(grid6-no-route ${GRID6} "from: left0to0/0" "to: 2/1toright1")
  routing_bad(grid6-no-route "grid6-no-route\\.yaml: ego\\.from/ego\\.to in .*grid6\\.net\\.xml: SUMO's router finds no route for vehicle class 'passenger' from edge 'left0to0/0' to edge '2/1toright1'")
  # The route of docs/networks.md from the feeder road's left lane: only its right
  # lane leads on, and the feeder road is too short for the change (4 s at 13.9 m/s).
  routing_scenario(grid6-lane-change ${GRID6} "route: [left_in, gneE16, left0to0/0, 0/0to1/0]" "lane: 1")
  routing_bad(grid6-lane-change "grid6-lane-change\\.yaml: ego\\.route in .*grid6\\.net\\.xml: edge 'left_in' is 53\\.4 m long, too short for the lane change from lane 'left_in_1' to lane 'left_in_0' \\(55\\.6 m and 5 m at either end\\)")
  routing_scenario(grid6-unknown-edge ${GRID6} "from: left_inn" "to: right_out")
  routing_bad(grid6-unknown-edge "grid6-unknown-edge\\.yaml: ego\\.from: edge 'left_inn' is not in the network .*grid6\\.net\\.xml \\(did you mean 'left_in'\\?\\)")
endif()

# SUMO's A10KW motorway game network (an OpenStreetMap import of Berlin's ring
# motorway) with its own motorway traffic: from the left lane of a three-lane
# carriageway to an exit only its right lane leads to, two lane changes on the
# first edge (SPEC 8.3), the exit ramp driven to its end.
set(A10KW "${ADVROAD_SUMO_HOME}/tools/game/A10KW")
if(EXISTS "${A10KW}/osm.net.xml")
  file(WRITE ${ROUTING}/a10kw-exit.yaml
"name: a10kw-exit
sumo:
  net: ${A10KW}/osm.net.xml
  routes: [${A10KW}/osm.passenger_mw.rou.xml]
ego:
  route: [290296351, 240042212, 151495018, 222448597#0]
  lane: 2
end:
  time_limit_s: 200
outputs:
  fcd: false
")
  routing_run(a10kw_exit a10kw-exit "${CHECK_METRICS} ${ROUTING}/a10kw-exit/metrics.json completed == true road_departures == 0 collisions == 0 background_vehicles '>' 50 && grep -q ',290296351_1,' ${ROUTING}/a10kw-exit/log.csv && grep -q ',290296351_0,' ${ROUTING}/a10kw-exit/log.csv && grep -q ',151495018_0,' ${ROUTING}/a10kw-exit/log.csv" TIMEOUT 900)
  # No lane of the first edge leads to an edge that does not follow it; the last
  # carriageway edge before the exit is too short to cross three lanes on.
  routing_scenario(a10kw-disconnected ${A10KW}/osm.net.xml "route: [290296351, 151495018]" "lane: 2")
  routing_bad(a10kw-disconnected "a10kw-disconnected\\.yaml: ego\\.route in .*osm\\.net\\.xml: ego route is not connected: no connection from lane '290296351_2' \\(edge '290296351'\\) to edge '151495018'")
  routing_scenario(a10kw-short ${A10KW}/osm.net.xml "route: [240042212, 151495018]" "lane: 3")
  routing_bad(a10kw-short "a10kw-short\\.yaml: ego\\.route in .*osm\\.net\\.xml: edge '240042212' is [0-9.]+ m long, too short for the lane change from lane '240042212_3' to lane '240042212_0'")
endif()

# SUMO's spreewaldring racing circuit (an OpenStreetMap import) allows only `vip` on
# its lanes: a vip ego departs and drives the first metres of the link road from the
# pits (routed by SUMO; the link road's hairpin is tighter than the car steers,
# docs/networks.md); a passenger car is refused at its first lane, and SUMO's router
# finds it no route.
set(SPREEWALD "${ADVROAD_SUMO_HOME}/tools/game/racing/spreewaldring.net.xml")
if(EXISTS "${SPREEWALD}")
  routing_scenario(spreewald-vip ${SPREEWALD} "vclass: vip" "from: 165986119#0" "to: 165986119#3" END "edge: 165986119#0" "pos: 10" "time_limit_s: 40")
  routing_run(spreewald_vip spreewald-vip "${CHECK_METRICS} ${ROUTING}/spreewald-vip/metrics.json completed == true road_departures == 0 collisions == 0 distance_m '>' 5")
  # The circuit's 2.5 km main loop (coarse OSM polylines: the reference is smoothed inside
  # the lane, SPEC 8.4) with dd-envelope: completed, and its mean speed at least 85 % of
  # the fastest speed profile of the road it drove at the car's a_max (config/vehicle.yaml's
  # a_comb_max, 1.6 m/s^2; docs/networks.md, "Coarse geometry").
  file(WRITE ${ROUTING}/spreewald-loop.yaml
"name: spreewald-loop
sumo:
  net: ${SPREEWALD}
ego:
  vclass: vip
  route: [\"172927073#2\", \"172927073#3\", \"172927073#4\", \"172927073#5\", \"172927073#6\", \"172927073#7\"]
controller:
  terminal: dd-envelope
end:
  time_limit_s: 500
outputs:
  fcd: false
")
  routing_run(spreewald_loop spreewald-loop "${CHECK_METRICS} ${ROUTING}/spreewald-loop/metrics.json completed == true road_departures == 0 failsafe_steps == 0 && ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/speed_profile.py ${ROUTING}/spreewald-loop/log.csv --a-max 1.6 --min-ratio 0.85")
  # The whole link road: its junction 1774846062 bends tighter than the car steers also
  # within the room its outline leaves (SPEC 8.4): refused, naming it.
  routing_scenario(spreewald-link ${SPREEWALD} "vclass: vip" "from: 165986119#0" "to: 165986119#3")
  routing_bad(spreewald-link "spreewald-link\\.yaml: ego\\.from/ego\\.to in .*spreewaldring\\.net\\.xml: junction '1774846062' is tighter than the car steers: the reference bends at [0-9.]+ 1/m on its lane ':1774846062_0_0'")
  routing_scenario(spreewald-passenger ${SPREEWALD} "route: [165986119#0, 165986119#1]")
  routing_bad(spreewald-passenger "spreewald-passenger\\.yaml: ego\\.route in .*spreewaldring\\.net\\.xml: the ego's lane '165986119#0_0' \\(edge '165986119#0', ego\\.lane 0\\) does not allow vehicle class 'passenger', it allows only vip; no lane of edge '165986119#0' does")
  routing_scenario(spreewald-passenger-routed ${SPREEWALD} "from: 165986119#0" "to: 165986119#3")
  routing_bad(spreewald-passenger-routed "spreewald-passenger-routed\\.yaml: ego\\.from/ego\\.to in .*: SUMO's router finds no route for vehicle class 'passenger' from edge '165986119#0' to edge '165986119#3'")
endif()

# run.foreign_net.NAME: the scenario ${RUNS}/NAME.yaml run through SUMO, and its
# .checks: metrics.json (completed, no departure, collision, red-light entry or
# teleport, and the EXTRA conditions), then every lane of log.csv open to passenger
# cars in NET, with at least MIN_RESTRICTED edges passed that close a lane to them.
function(advroad_foreign_net_run name net min_restricted extra)
  set(out ${RUNS}/${name})
  add_test(NAME run.foreign_net.${name} COMMAND $<TARGET_FILE:advroad> run ${RUNS}/${name}.yaml --out ${out})
  add_test(NAME run.foreign_net.${name}.checks
           COMMAND sh -c "${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${out}/metrics.json completed == true road_departures == 0 collisions == 0 red_light_entries == 0 teleports == 0 ${extra} && ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_lane_classes.py ${net} ${out}/log.csv passenger --min-restricted-edges ${min_restricted}")
  set_tests_properties(run.foreign_net.${name} PROPERTIES LABELS "sumo;integration;foreign_net" TIMEOUT 900)
  set_tests_properties(run.foreign_net.${name}.checks PROPERTIES LABELS "sumo;integration;foreign_net"
                       DEPENDS run.foreign_net.${name})
endfunction()

# SUMO's Bologna "acosta" scenario (sumolib's RealWorld scenarios): a city network
# with 16 signalised junctions, bus lanes and edges as short as 0.2 m, with its own
# traffic (its routes and buses, the vTypes and signal programs of its additional
# files, ~500 vehicles in the run). The ego, routed by SUMO for the passenger class
# from edge 78[0] to 134b (1.8 km, dd-envelope at 2 s): three signalised junctions
# (a red light at the first), four edges whose right lane is a bus lane beside the
# ego's, and the 0.2 m edge 77cd before a junction where SUMO 1.15 failed an
# assertion until the ego was held there (internal_lane_hold.hpp). No lane it drove
# may be closed to passenger cars by the network's own permissions.
set(ACOSTA "${ADVROAD_SUMO_HOME}/tools/sumolib/scenario/scenarios/RealWorld/acosta")
if(EXISTS "${ACOSTA}/acosta_buslanes.net.xml")
  file(WRITE ${RUNS}/acosta.yaml
"name: acosta-bologna
sumo:
  net: ${ACOSTA}/acosta_buslanes.net.xml
  additional: [${ACOSTA}/acosta_vtypes.add.xml, ${ACOSTA}/acosta_bus_stops.add.xml, ${ACOSTA}/acosta_tls.add.xml]
  routes: [${ACOSTA}/acosta.rou.xml, ${ACOSTA}/acosta_busses.add.xml]
ego:
  from: \"78[0]\"
  to: 134b
controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  time_limit_s: 260
outputs:
  fcd: false
")
  advroad_foreign_net_run(acosta ${ACOSTA}/acosta_buslanes.net.xml 4 "distance_m '>' 1700 background_vehicles '>' 100")
  # The left turn at junction 1 from the left lane of edge 1 through the split
  # internal lane :1_3_1 then :1_6_0 (the route from 78[1][1] to 125 SUMO's router
  # gives, cut to the 65 m edge before the junction and 20 m after it; no traffic, SUMO
  # started at 60 s so that the light before it is green). moveToXY never maps the ego
  # to :1_6_0 (hidden_internal_lanes.hpp): SUMO's lanes must run through it, and SUMO's
  # lane position must stay within 0.5 m of the plant's front along the lane (held at
  # the end of :1_3_1 it fell 2.2 m behind; a step's travel is up to 0.7 m here).
  file(WRITE ${RUNS}/acosta_split_lane.yaml
"name: acosta-split-lane
sumo:
  net: ${ACOSTA}/acosta_buslanes.net.xml
  args: [--begin, \"60\"]
ego:
  route: [1b, \"1\", \"204a[0]\"]
  lane: 1
controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  edge: \"204a[0]\"
  pos: 20
  time_limit_s: 40
outputs:
  fcd: true
")
  advroad_foreign_net_run(acosta_split_lane ${ACOSTA}/acosta_buslanes.net.xml 0 "distance_m '>' 100")
  # --length: the car of config/vehicle.yaml.
  add_test(NAME run.foreign_net.acosta_split_lane.sync
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_ego_sync.py ${ACOSTA}/acosta_buslanes.net.xml
                   ${RUNS}/acosta_split_lane/log.csv ${RUNS}/acosta_split_lane/fcd.xml --length 4.52 --tolerance 0.5
                   --lanes "1_1,:1_3_1,:1_6_0,204a[0]_1")
  set_tests_properties(run.foreign_net.acosta_split_lane.sync PROPERTIES LABELS "sumo;integration;foreign_net"
                       DEPENDS run.foreign_net.acosta_split_lane)
  # A right turn through junction 81 (edge 180 to 181, no traffic) whose internal lane
  # :81_5_0 the reference would bend through at more than the car steers (0.255 1/m):
  # with the junction's outline as its band (SPEC 8.4, road.junction_e_max_m) the
  # reference stays below it there and the car drives the route; without that band the
  # route is refused, naming the junction.
  foreach(variant IN ITEMS tight_junction tight_junction_off)
    if(variant STREQUAL "tight_junction_off")
      set(road "road:\n  junction_e_max_m: 0\n")
    else()
      set(road "")
    endif()
    file(WRITE ${RUNS}/acosta_${variant}.yaml
"name: acosta-${variant}
sumo:
  net: ${ACOSTA}/acosta_buslanes.net.xml
ego:
  route: [\"180\", \"181\"]
${road}controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  time_limit_s: 60
outputs:
  fcd: false
")
  endforeach()
  advroad_foreign_net_run(acosta_tight_junction ${ACOSTA}/acosta_buslanes.net.xml 0 "distance_m '>' 250")
  add_test(NAME run.foreign_net.acosta_tight_junction.kappa
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_junction_curvature.py
                   ${RUNS}/acosta_tight_junction/log.csv 81 0.255)
  set_tests_properties(run.foreign_net.acosta_tight_junction.kappa PROPERTIES LABELS "sumo;integration;foreign_net"
                       DEPENDS run.foreign_net.acosta_tight_junction)
  add_test(NAME bad_input.foreign_net.acosta_tight_junction_off
           COMMAND ${EXPECT_BAD} ${RUNS}/bad/acosta_tight_junction_off 2
                   "acosta_tight_junction_off\\.yaml: ego\\.route in .*: junction '81' is tighter than the car steers: the reference bends at [0-9.]+ 1/m on its lane ':81_5_0' .*road\\.junction_e_max_m is 0"
                   -- $<TARGET_FILE:advroad> run ${RUNS}/acosta_tight_junction_off.yaml --out out)
  set_tests_properties(bad_input.foreign_net.acosta_tight_junction_off PROPERTIES LABELS "sumo;bad_input;foreign_net")
endif()

# SUMO's DRT game network (tools/game/DRT: an OpenStreetMap import of a city, with
# sidewalks, bike and bus lanes beside the roads), with background traffic from
# randomTrips.py (seed 42, a passenger car every 0.6 s for 150 s, routed by
# duarouter) written into the build tree. The ego, routed by SUMO from the second
# lane of a four-lane road (its first is a sidewalk) 1 km to edge 670062912#1
# through four signalised junctions (dd-envelope at 2 s): completed, no departure,
# collision or red-light entry, and no lane driven that the network closes to cars.
set(DRT "${ADVROAD_SUMO_HOME}/tools/game/DRT/osm.net.xml")
set(RANDOM_TRIPS "${ADVROAD_SUMO_HOME}/tools/randomTrips.py")
if(EXISTS "${DRT}" AND EXISTS "${RANDOM_TRIPS}")
  add_test(NAME foreign_net.drt_random_trips
           COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=${ADVROAD_SUMO_HOME} ${Python3_EXECUTABLE} ${RANDOM_TRIPS} -n ${DRT}
                   --seed 42 --begin 0 --end 150 --period 0.6 --vehicle-class passenger --validate --fringe-factor 5
                   --min-distance 300 -o ${RUNS}/drt.trips.xml -r ${RUNS}/drt.rou.xml)
  set_tests_properties(foreign_net.drt_random_trips PROPERTIES LABELS "sumo;foreign_net" FIXTURES_SETUP drt_trips)
  file(WRITE ${RUNS}/drt.yaml
"name: drt-osm-city
sumo:
  net: ${DRT}
  routes: [${RUNS}/drt.rou.xml]
ego:
  from: \"153021549\"
  to: \"670062912#1\"
  lane: 1
controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  time_limit_s: 150
outputs:
  fcd: false
")
  advroad_foreign_net_run(drt ${DRT} 5 "distance_m '>' 900 background_vehicles '>' 100")
  set_tests_properties(run.foreign_net.drt PROPERTIES FIXTURES_REQUIRED drt_trips)
endif()

# A road with a bus lane onto a busway (routing/buslane.*), built by netconvert here:
# a bus departs on the bus lane and drives it; a passenger car is refused where its
# route breaks.
find_program(ADVROAD_NETCONVERT netconvert)
if(ADVROAD_NETCONVERT)
  set(BUSNET ${ROUTING}/buslane.net.xml)
  set(SRC ${CMAKE_CURRENT_SOURCE_DIR}/routing/buslane)
  add_test(NAME routing.netconvert_buslane
           COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=${ADVROAD_SUMO_HOME} ${ADVROAD_NETCONVERT} --node-files ${SRC}.nod.xml
                   --edge-files ${SRC}.edg.xml --connection-files ${SRC}.con.xml --no-turnarounds true --output-file ${BUSNET})
  set_tests_properties(routing.netconvert_buslane PROPERTIES LABELS "sumo;routing" FIXTURES_SETUP buslane_net)
  set(ROUTE "route: [road_in, busway, road_out]")
  foreach(case bus-lane bus-type)
    if(case STREQUAL bus-lane)
      routing_scenario(${case} ${BUSNET} "vclass: bus" "${ROUTE}" "lane: 1")
    else()  # the vType of the routes file, routed by SUMO
      routing_scenario(${case} ${BUSNET} "type: ego_bus" "from: road_in" "to: road_out" "lane: 1")
    endif()
    routing_run(${case} ${case} "${CHECK_METRICS} ${ROUTING}/${case}/metrics.json completed == true road_departures == 0 distance_m '>' 550 && grep -q ',busway_0' ${ROUTING}/${case}/log.csv"
                PROPERTIES FIXTURES_REQUIRED buslane_net)
  endforeach()
  # The vType, the lanes' classes and the router through TraCI (an external sumo).
  add_test(NAME run.routing.bus-type.traci
           COMMAND $<TARGET_FILE:advroad> run ${ROUTING}/bus-type.yaml --sumo-mode traci --out ${ROUTING}/bus-type-traci)
  add_test(NAME run.routing.bus-type.traci.checks
           COMMAND sh -c "${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${ROUTING}/bus-type-traci/metrics.json completed == true distance_m '>' 550 && grep -q ',busway_0' ${ROUTING}/bus-type-traci/log.csv")
  set_tests_properties(run.routing.bus-type.traci PROPERTIES LABELS "sumo;integration;routing;traci" TIMEOUT 600
                       FIXTURES_REQUIRED buslane_net)
  set_tests_properties(run.routing.bus-type.traci.checks PROPERTIES LABELS "sumo;integration;routing;traci"
                       DEPENDS run.routing.bus-type.traci)
  set(NEEDS_NET FIXTURES_REQUIRED buslane_net)
  routing_scenario(car-on-busway ${BUSNET} "${ROUTE}")
  routing_bad(car-on-busway "car-on-busway\\.yaml: ego\\.route in .*buslane\\.net\\.xml: ego route cannot be driven by vehicle class 'passenger': from lane 'road_in_0' \\(edge 'road_in'\\) to edge 'busway' it passes lane 'busway_0', which allows only bus" ${NEEDS_NET})
  routing_scenario(car-in-bus-lane ${BUSNET} "${ROUTE}" "lane: 1")
  routing_bad(car-in-bus-lane "car-in-bus-lane\\.yaml: ego\\.route in .*: the ego's lane 'road_in_1' \\(edge 'road_in', ego\\.lane 1\\) does not allow vehicle class 'passenger', it allows only bus; ego\\.lane 0 does" ${NEEDS_NET})
  routing_scenario(car-routed ${BUSNET} "from: road_in" "to: road_out")
  routing_bad(car-routed "car-routed\\.yaml: ego\\.from/ego\\.to in .*buslane\\.net\\.xml: SUMO's router finds no route for vehicle class 'passenger' from edge 'road_in' to edge 'road_out'" ${NEEDS_NET})
  routing_scenario(type-of-other-size ${BUSNET} "type: city_bus" "${ROUTE}")
  routing_bad(type-of-other-size "type-of-other-size\\.yaml: ego\\.type 'city_bus' is 12\\.000 m long and 2\\.550 m wide, the car of .*vehicle\\.yaml is 4\\.520 m long and 1\\.817 m wide" ${NEEDS_NET})
  routing_scenario(type-unknown ${BUSNET} "type: ego_buss" "${ROUTE}")
  routing_bad(type-unknown "type-unknown\\.yaml: ego\\.type 'ego_buss' is not a vType of the scenario's SUMO files \\(did you mean 'ego_bus'\\?\\)" ${NEEDS_NET})
endif()

# Keys read before SUMO starts (the network need not exist as a network).
set(ANYNET ${PROJECT_SOURCE_DIR}/sumo_nets/city.edg.xml)
routing_scenario(vclass-typo ${ANYNET} "vclass: buss" "route: [k0]")
routing_bad(vclass-typo "vclass-typo\\.yaml: ego\\.vclass: unknown SUMO vehicle class 'buss' \\(did you mean 'bus'\\?\\)")
routing_scenario(route-and-from ${ANYNET} "route: [k0]" "from: k0" "to: k7")
routing_bad(route-and-from "route-and-from\\.yaml: ego\\.route and ego\\.from/ego\\.to/ego\\.via exclude each other")
routing_scenario(from-without-to ${ANYNET} "from: k0")
routing_bad(from-without-to "from-without-to\\.yaml: ego\\.to is required with ego\\.from")
routing_scenario(vclass-and-type ${ANYNET} "vclass: bus" "type: ego_bus" "route: [k0]")
routing_bad(vclass-and-type "vclass-and-type\\.yaml: ego\\.vclass and ego\\.type exclude each other")

# A priority junction built by netconvert here (traffic/priority.*): the ego crosses
# the major road from the minor one (its link yields, state m) through a car every
# 10 s on the major road, with dd-envelope at 2 s. It waits for a gap of
# traffic.yield_gap_s after it could be at the line (it waits there: the free drive
# takes about 32 s), crosses, and completes without a collision.
if(ADVROAD_NETCONVERT)
  set(PRIORITY_NET ${RUNS}/priority.net.xml)
  set(PRIORITY ${CMAKE_CURRENT_SOURCE_DIR}/traffic/priority)
  add_test(NAME traffic.netconvert_priority
           COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=${ADVROAD_SUMO_HOME} ${ADVROAD_NETCONVERT} --node-files ${PRIORITY}.nod.xml
                   --edge-files ${PRIORITY}.edg.xml --no-turnarounds true --output-file ${PRIORITY_NET})
  set_tests_properties(traffic.netconvert_priority PROPERTIES LABELS "sumo;traffic" FIXTURES_SETUP priority_net)
  file(WRITE ${RUNS}/priority-yield.yaml
"name: priority-yield
sumo:
  net: ${PRIORITY_NET}
  routes: [${PRIORITY}.rou.xml]
ego:
  route: [minor_in, minor_out]
controller:
  terminal: dd-envelope
  horizon_s: 2.0
end:
  time_limit_s: 150
outputs:
  fcd: false
")
  add_test(NAME run.traffic.priority_yield COMMAND $<TARGET_FILE:advroad> run ${RUNS}/priority-yield.yaml --out ${RUNS}/priority-yield)
  add_test(NAME run.traffic.priority_yield.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/priority-yield/metrics.json
                   completed == true collisions == 0 other_collisions == 0 road_departures == 0 teleports == 0
                   background_vehicles > 0 sim_time_s > 40)
  set_tests_properties(run.traffic.priority_yield PROPERTIES LABELS "sumo;integration;traffic" TIMEOUT 600
                       FIXTURES_REQUIRED priority_net)
  set_tests_properties(run.traffic.priority_yield.metrics PROPERTIES LABELS "sumo;integration;traffic"
                       DEPENDS run.traffic.priority_yield)
endif()

# A fleet on the city road (scenarios/city-fleet.yaml's network and traffic, the ego
# stopping 60 m after the side-road junction): at shares 0.3 and 1.0 of the departing
# cars the controller drives them, and no collision involves a controlled vehicle.
foreach(share 0.3 1.0)
  add_test(NAME run.fleet.city_share_${share}
           COMMAND $<TARGET_FILE:advroad> run ${CMAKE_CURRENT_SOURCE_DIR}/fleet/city-fleet-short.yaml --fleet-share ${share}
                   --out ${RUNS}/fleet-city-${share})
  add_test(NAME run.fleet.city_share_${share}.metrics
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.py ${RUNS}/fleet-city-${share}/metrics.json
                   completed == true collisions == 0 fleet_collisions == 0 fleet_errors == 0 fleet_vehicles > 0
                   fleet_road_departures == 0 fleet_red_light_entries == 0 red_light_entries == 0 network_trips >= 0)
  set_tests_properties(run.fleet.city_share_${share} PROPERTIES LABELS "sumo;integration;fleet" TIMEOUT 1500)
  set_tests_properties(run.fleet.city_share_${share}.metrics PROPERTIES LABELS "sumo;integration;fleet"
                       DEPENDS run.fleet.city_share_${share})
endforeach()
