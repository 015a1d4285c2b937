# advroad check (the regression gate) and advroad compare.

# Unit tests of the baseline rules, the comparison table, the share study's table, the
# metrics schema and the process pool (the advroad program's libraries of them).
advroad_add_test(test_gate
  SOURCES test_baseline.cpp test_compare_table.cpp test_metric_schema.cpp test_process_pool.cpp test_share_table.cpp
  LIBS advroad_cli_tables advroad_cli_jobs advroad_sim nlohmann_json::nlohmann_json fmt::fmt
  LABELS gate)
target_include_directories(test_gate PRIVATE ${PROJECT_SOURCE_DIR}/tools/advroad)
target_compile_definitions(test_gate PRIVATE ADVROAD_GATE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             ADVROAD_BASELINES="${PROJECT_SOURCE_DIR}/tests/baselines")

find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.sh)
set(ADVROAD $<TARGET_FILE:advroad>)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${WORK})

function(gate_case name code pattern)
  add_test(NAME gate.${name} COMMAND ${EXPECT} ${code} "${pattern}" -- ${ARGN} WORKING_DIRECTORY ${WORK})
  set_tests_properties(gate.${name} PROPERTIES LABELS "gate;cli")
endfunction()

# --- advroad check on stored metrics (fast) ----------------------------------------
# sample-run.json / sample-departure.json: metrics.json of real runs (dd-adaptive and
# none at 2 s on the first 220 m of the city road; none leaves the road).
gate_case(check.clean 0 "ok: all [0-9]+ gated metrics within the baseline"
          ${ADVROAD} check --baseline ${DATA}/sample-baseline.json ${DATA}/sample-run.json)
gate_case(check.violated_names_the_metric 1 "REGRESSION min_edge_margin_m 0.415565 < 0.5"
          ${ADVROAD} check --baseline ${DATA}/violated-baseline.json ${DATA}/sample-run.json)
gate_case(check.departure_is_a_regression 1 "REGRESSION completed false, must be true"
          ${ADVROAD} check --baseline ${DATA}/departure-baseline.json ${DATA}/sample-departure.json)
gate_case(check.any_file_regressing_fails 1 "REGRESSION min_edge_margin_m"
          ${ADVROAD} check --baseline ${DATA}/violated-baseline.json ${DATA}/sample-run.json ${DATA}/sample-run.json)
gate_case(check.malformed_baseline 2 "bad-json.json: not JSON"
          ${ADVROAD} check --baseline ${DATA}/bad-json.json ${DATA}/sample-run.json)
gate_case(check.unknown_rule 2 "metrics.min_edge_margin_m: unknown key 'tolerance'"
          ${ADVROAD} check --baseline ${DATA}/bad-rule.json ${DATA}/sample-run.json)
gate_case(check.wrong_run 2 "terminal is dd-adaptive, the baseline .* is for terminal nndk-adaptive"
          ${ADVROAD} check --baseline ${DATA}/wrong-run-baseline.json ${DATA}/sample-run.json)
gate_case(check.missing_baseline 2 "nope.json: baseline file not found"
          ${ADVROAD} check --baseline nope.json ${DATA}/sample-run.json)
gate_case(check.missing_metrics 2 "nope.json: metrics file not found"
          ${ADVROAD} check --baseline ${DATA}/sample-baseline.json nope.json)
gate_case(check.update_needs_one_run 2 "give one METRICS.json, not 2"
          ${ADVROAD} check --baseline new.json --update ${DATA}/sample-run.json ${DATA}/sample-run.json)
add_test(NAME gate.check.update
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/update_roundtrip.sh ${ADVROAD} ${WORK}/update ${DATA})
set_tests_properties(gate.check.update PROPERTIES LABELS "gate;cli")

# The metrics section of docs/outputs.md is generated from the schema; stale docs fail.
add_test(NAME gate.schema.docs_up_to_date
         COMMAND ${EXPECT} 0 "up to date" -- ${ADVROAD} schema --doc ${PROJECT_SOURCE_DIR}/docs/outputs.md --check)
set_tests_properties(gate.schema.docs_up_to_date PROPERTIES LABELS "gate;cli")

# --- advroad compare ---------------------------------------------------------------
# The city road's first bend (tests/CMakeLists.txt writes it).
set(COMPARE ${CMAKE_CURRENT_BINARY_DIR}/compare)
advroad_write_city_first_bend(${COMPARE}/city-short.yaml)
set(SHORT ${COMPARE}/city-short.yaml)
add_test(NAME gate.compare.two_variants
         COMMAND ${ADVROAD} compare ${SHORT} --variants dd-adaptive@2,none@2 --jobs 2 --out ${COMPARE}/out)
set_tests_properties(gate.compare.two_variants PROPERTIES LABELS "gate;sumo;integration" TIMEOUT 600 FIXTURES_SETUP gate_compare)
add_test(NAME gate.compare.table
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_table.py ${COMPARE}/out city dd-adaptive@2 none@2)
set_tests_properties(gate.compare.table PROPERTIES LABELS "gate;sumo;integration" FIXTURES_REQUIRED gate_compare)

gate_case(compare.unknown_terminal 2 "--variants item 'fast@2'"
          ${ADVROAD} compare ${SHORT} --variants dd-adaptive@2,fast@2 --out never)
gate_case(compare.bad_horizon 2 "'dd-adaptive@soon': the horizon after '@' must be 'long'"
          ${ADVROAD} compare ${SHORT} --variants dd-adaptive@soon --out never)
gate_case(compare.horizon_off_the_grid 2 "mpc.horizon_s = 2.01 must be a whole number of steps"
          ${ADVROAD} compare ${SHORT} --variants dd-adaptive@2.01 --out never)
gate_case(compare.nndk_needs_a_network 2 "nndk-adaptive needs the network file"
          ${ADVROAD} compare ${SHORT} --variants nndk-adaptive@2 --out never)
gate_case(compare.missing_scenario 2 "nope.yaml"
          ${ADVROAD} compare nope.yaml --variants dd-adaptive@2 --out never)
gate_case(compare.needs_out 2 "--out"
          ${ADVROAD} compare ${SHORT} --variants dd-adaptive@2)
# --shares (a fleet study; the runs are in tests/cluster: cluster.shards.compare_shares).
set(BRIEF ${PROJECT_SOURCE_DIR}/tests/plugin/fleet/city-fleet-brief.yaml)
file(WRITE ${COMPARE}/city-fleet-type.yaml
"name: city-fleet-type
sumo:
  net: ${ADVROAD_SUMO_NET_DIR}/city-signal.net.xml
  routes: [${PROJECT_SOURCE_DIR}/sumo_nets/city-signal.rou.xml]
ego:
  route: [k0, k1, k2]
  vehicle: ${PROJECT_SOURCE_DIR}/config/vehicle.yaml
fleet:
  type: car
")
gate_case(compare.shares_out_of_range 2 "--shares item '1.5': a share must be a fraction in \\[0, 1\\]"
          ${ADVROAD} compare ${BRIEF} --shares 0,1.5 --out never)
gate_case(compare.shares_empty 2 "--shares lists no share" ${ADVROAD} compare ${BRIEF} --shares , --out never)
gate_case(compare.shares_twice 2 "--shares lists share 0.3 twice" ${ADVROAD} compare ${BRIEF} --shares 0.3,0.30 --out never)
gate_case(compare.shares_without_fleet 2 "city-short.yaml: --shares needs a scenario with a fleet"
          ${ADVROAD} compare ${SHORT} --shares 0,1 --out never)
gate_case(compare.shares_of_a_fleet_type 2 "city-fleet-type.yaml: --shares: fleet.type 'car' would drive its vehicles at every share"
          ${ADVROAD} compare ${COMPARE}/city-fleet-type.yaml --shares 0,1 --out never)
gate_case(compare.shares_with_two_variants 2 "--shares runs every share with one variant, --variants lists 2"
          ${ADVROAD} compare ${BRIEF} --shares 0,1 --variants dd-envelope@2,none@2 --out never)
# Bad input writes nothing.
add_test(NAME gate.compare.bad_input_writes_nothing
         COMMAND sh -c "! test -e never" WORKING_DIRECTORY ${WORK})
set_tests_properties(gate.compare.bad_input_writes_nothing PROPERTIES LABELS "gate;cli"
  DEPENDS "gate.compare.unknown_terminal;gate.compare.bad_horizon;gate.compare.horizon_off_the_grid;gate.compare.nndk_needs_a_network;gate.compare.missing_scenario;gate.compare.shares_out_of_range;gate.compare.shares_empty;gate.compare.shares_twice;gate.compare.shares_without_fleet;gate.compare.shares_of_a_fleet_type;gate.compare.shares_with_two_variants")

# --- The gate on the bundled scenarios (tests/baselines/) ---------------------------
# dd-adaptive at 2 s runs in tests/plugin (run.<net>.dd_adaptive); nndk-adaptive here.
set(RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(BASELINES ${PROJECT_SOURCE_DIR}/tests/baselines)
foreach(net city country)
  add_test(NAME gate.run.${net}.nndk_adaptive
           COMMAND ${ADVROAD} run ${PROJECT_SOURCE_DIR}/scenarios/${net}.yaml --terminal nndk-adaptive --horizon-s 2
                   --out ${RUNS}/${net}-nndk-adaptive)
  set_tests_properties(gate.run.${net}.nndk_adaptive PROPERTIES LABELS "gate;sumo;integration" TIMEOUT 900
                       FIXTURES_SETUP gate_run_${net}_nndk)
  add_test(NAME gate.baseline.${net}.nndk_adaptive
           COMMAND ${EXPECT} 0 "ok: all [0-9]+ gated metrics" -- ${ADVROAD} check --baseline ${BASELINES}/${net}-nndk-adaptive.json
                   ${RUNS}/${net}-nndk-adaptive/metrics.json)
  set_tests_properties(gate.baseline.${net}.nndk_adaptive PROPERTIES LABELS "gate;sumo;integration"
                       FIXTURES_REQUIRED gate_run_${net}_nndk)
  if(NOT "plugin" IN_LIST ADVROAD_SKIP)
    add_test(NAME gate.baseline.${net}.dd_adaptive
             COMMAND ${EXPECT} 0 "ok: all [0-9]+ gated metrics" -- ${ADVROAD} check --baseline ${BASELINES}/${net}-dd-adaptive.json
                     ${CMAKE_BINARY_DIR}/tests/plugin/runs/${net}-dd-adaptive/metrics.json)
    set_tests_properties(gate.baseline.${net}.dd_adaptive PROPERTIES LABELS "gate;sumo;integration" DEPENDS run.${net}.dd_adaptive)
  endif()
endforeach()
