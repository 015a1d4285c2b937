# Bad input: every case runs one advroad command in a fresh folder and asserts
#  - the documented exit code (2: bad input, cli_common.hpp),
#  - a one-line message naming the file, key or value (the pattern below),
#  - that nothing was half-written: the folder holds afterwards exactly what it held
#    before (no output folder from --out, no partial file, no SUMO staging folder).
# See expect_bad_input.sh. The malformed files are in bad/ (each says what is wrong
# with it); the kernel files are made from a good kernel by make_bad_kernels.sh.
#
# Related cases elsewhere, not repeated here: tests/cli/CMakeLists.txt (advroad
# kernel: zero, negative and too large kappa-max, grid, game, format, missing
# vehicle, missing output folder), tests/plugin/test_scenario.cpp (scenario
# files: syntax, typo'd keys, types, missing files and keys, as a unit test).
set(EXPECT_BAD ${CMAKE_CURRENT_SOURCE_DIR}/expect_bad_input.sh)
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set(BAD_KERNELS ${REL}/bad_kernels)
set(CITY ${PROJECT_SOURCE_DIR}/scenarios/city.yaml)

# bad_input(NAME EXIT PATTERN [TOUCH FILE...] COMMAND ARG...)
function(bad_input name code pattern)
  cmake_parse_arguments(B "" "" "TOUCH;COMMAND" ${ARGN})
  set(touch)
  foreach(file IN LISTS B_TOUCH)
    list(APPEND touch --touch ${file})
  endforeach()
  add_test(NAME bad_input.${name} COMMAND ${EXPECT_BAD} ${REL}/bad_input/${name} ${code} ${pattern} ${touch} -- ${B_COMMAND})
  set_tests_properties(bad_input.${name} PROPERTIES LABELS "reliability;bad_input")
endfunction()

add_test(NAME bad_input.make_kernels COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_bad_kernels.sh ${ADVROAD} ${BAD_KERNELS})
set_tests_properties(bad_input.make_kernels PROPERTIES LABELS "reliability;bad_input" FIXTURES_SETUP bad_kernels)

# The table. Every command writes (if it wrote) into `out` or `out.png` of its folder.
#         name                      exit  message (regex)
bad_input(yaml_syntax_error         2 "syntax\\.yaml:7: YAML syntax error: end of sequence flow not found"
          COMMAND ${ADVROAD} run ${BAD}/syntax.yaml --out out)
bad_input(unknown_key               2 "unknown_key\\.yaml:7: unknown key 'controler' \\(did you mean 'controller'\\?\\)"
          COMMAND ${ADVROAD} run ${BAD}/unknown_key.yaml --out out)
bad_input(wrong_type                2 "wrong_type\\.yaml: controller: key 'horizon_s' must be a number, got 'two'"
          COMMAND ${ADVROAD} run ${BAD}/wrong_type.yaml --out out)
bad_input(negative_yield_gap        2 "negative_yield_gap\\.yaml: traffic\\.yield_gap_s must be a time gap >= 0 \\[s\\]"
          COMMAND ${ADVROAD} run ${BAD}/negative_yield_gap.yaml --out out)
bad_input(empty_file                2 "empty\\.yaml: file is empty"
          COMMAND ${ADVROAD} run ${BAD}/empty.yaml --out out)
bad_input(missing_scenario          2 "no-such\\.yaml: file not found"
          COMMAND ${ADVROAD} run no-such.yaml --out out)
bad_input(negative_horizon          2 "--horizon-s: mpc\\.horizon_s = -2 must be > 0"
          COMMAND ${ADVROAD} run ${CITY} --horizon-s -2 --out out)
bad_input(zero_horizon              2 "--horizon-s: mpc\\.horizon_s = 0 must be > 0"
          COMMAND ${ADVROAD} stress --roads 1 --horizon-s 0 --out out)
bad_input(infinite_horizon          2 "mpc\\.horizon_s = inf must be > 0"
          COMMAND ${ADVROAD} run ${CITY} --horizon-s inf --out out)
bad_input(horizon_not_step_multiple 2 "mpc\\.horizon_s = 2\\.03 must be a whole number of steps ts"
          COMMAND ${ADVROAD} run ${CITY} --horizon-s 2.03 --out out)
bad_input(unknown_terminal_run      2 "--terminal: unknown terminal constraint 'dd-adaptiv' \\(valid: "
          COMMAND ${ADVROAD} run ${CITY} --terminal dd-adaptiv --out out)
bad_input(unknown_terminal_stress   2 "--variants: unknown terminal constraint 'zdd' \\(valid: "
          COMMAND ${ADVROAD} stress --roads 1 --variants dd-adaptive,zdd --out out)
bad_input(missing_net               2 "missing_net\\.yaml: sumo\\.net file not found: .*no-such\\.net\\.xml"
          COMMAND ${ADVROAD} run ${BAD}/missing_net.yaml --out out)
bad_input(missing_routes            2 "missing_routes\\.yaml: sumo\\.routes file not found: .*no-such\\.rou\\.xml"
          COMMAND ${ADVROAD} run ${BAD}/missing_routes.yaml --out out)
bad_input(malformed_net             2 "truncated_net\\.yaml: SUMO refused to start: unexpected end of input In file '.*truncated\\.net\\.xml' At line/column 6/1"
          COMMAND ${ADVROAD} run ${BAD}/truncated_net.yaml --out out)
bad_input(malformed_net_traci       2 "truncated_net\\.yaml: SUMO refused to start: unexpected end of input In file '.*truncated\\.net\\.xml'"
          COMMAND ${ADVROAD} run ${BAD}/truncated_net.yaml --sumo-mode traci --out out)
bad_input(edge_not_in_net           2 "unknown_edge\\.yaml: ego\\.route in .*city\\.net\\.xml: .*edge 'nowhere' is not in the network"
          COMMAND ${ADVROAD} run ${BAD}/unknown_edge.yaml --out out)
bad_input(disconnected_route        2 "disconnected\\.yaml: ego\\.route in .*: ego route is not connected: no connection from lane 'k0_0' .* to edge 'k2'"
          COMMAND ${ADVROAD} run ${BAD}/disconnected.yaml --out out)
bad_input(lane_narrower_than_car    2 "narrow_lane\\.yaml: ego\\.route in .*narrow\\.net\\.xml: lane 'narrow_0' is 1\\.50 m wide, narrower than the car \\(1\\.82 m"
          COMMAND ${ADVROAD} run ${BAD}/narrow_lane.yaml --out out)
bad_input(stress_lane_too_narrow    2 "--half-width: lane half-widths 0\\.8 / 0\\.8 m are narrower than the car's half-width 0\\.9085 m"
          COMMAND ${ADVROAD} stress --roads 1 --half-width 0.8 --out out)
bad_input(nan_vehicle_parameter     2 "nan_vehicle\\.yaml: vehicle: key 'a_comb_max' must be finite, got \\.nan"
          COMMAND ${ADVROAD} run ${BAD}/nan_vehicle_scenario.yaml --out out)
bad_input(infinite_mpc_weight       2 "inf_mpc\\.yaml: mpc\\.weights: key 'q_d' must be finite, got \\.inf"
          COMMAND ${ADVROAD} stress --roads 1 --config ${BAD}/inf_mpc.yaml --out out)
bad_input(nan_kernel_parameter      2 "--half-width must be a finite number of metres, got nan"
          COMMAND ${ADVROAD} kernel --kappa-max 0.1 --half-width nan --out out.bin)
bad_input(truncated_kernel          2 "truncated\\.bin: 1000 cell bytes, the sidecar's grid has 1287"
          COMMAND ${ADVROAD} plot kernel ${BAD_KERNELS}/truncated.bin --out out.png)
bad_input(kernel_sidecar_mismatch   2 "mismatch\\.npy: NumPy header does not match the sidecar's grid"
          COMMAND ${ADVROAD} plot kernel ${BAD_KERNELS}/mismatch.npy --out out.png)
bad_input(kernel_without_sidecar    2 "lonely\\.json: sidecar not found"
          COMMAND ${ADVROAD} plot kernel ${BAD_KERNELS}/lonely.bin --out out.png)
bad_input(nn_wrong_layer_shapes     2 "nn_wrong_shape\\.json: .*layers\\[1\\]\\.weights has 12 columns, expected 16"
          COMMAND ${ADVROAD} stress --roads 1 --variants nndk-adaptive --network ${BAD}/nn_wrong_shape.json --out out)
bad_input(nn_wrong_layer_shapes_plot 2 "nn_wrong_shape\\.json: .*layers\\[1\\]\\.weights has 12 columns, expected 16"
          COMMAND ${ADVROAD} plot nn ${BAD}/nn_wrong_shape.json --kernel ${BAD_KERNELS}/good.bin --out out.png)
bad_input(nn_without_kmax_range     2 "nn_no_kmax_range\\.json: 'kmax_range' is missing"
          COMMAND ${ADVROAD} stress --roads 1 --variants nndk-adaptive --network ${BAD}/nn_no_kmax_range.json --out out)
bad_input(nn_without_d_range        2 "nn_no_d_range\\.json: 'd_range' is missing"
          COMMAND ${ADVROAD} stress --roads 1 --variants nndk-adaptive --network ${BAD}/nn_no_d_range.json --out out)
bad_input(nn_certify_without_range  2 "nn_no_kmax_range\\.json: 'kmax_range' is missing"
          COMMAND ${ADVROAD} nn-certify ${BAD}/nn_no_kmax_range.json --out out)
bad_input(nndk_without_network      2 "nndk-adaptive needs --network FILE"
          COMMAND ${ADVROAD} stress --roads 1 --variants nndk-adaptive --out out)
bad_input(unwritable_output_run     2 "out/run: output folder cannot be created: .*/out is not a folder"
          TOUCH out COMMAND ${ADVROAD} run ${CITY} --out out/run)
bad_input(stress_leader_decel       2 "--leader-decel 0\\.000000 must be a deceleration > 0"
          COMMAND ${ADVROAD} stress --roads 1 --leader --leader-decel 0 --out out)
bad_input(stress_start_speed        2 "--start-speed 30\\.000000 must be in \\[0, --speed-limit\\]"
          COMMAND ${ADVROAD} stress --roads 1 --start-speed 30 --out out)
bad_input(unwritable_output_stress  2 "out/stress: output folder cannot be created"
          TOUCH out COMMAND ${ADVROAD} stress --roads 1 --out out/stress)
bad_input(option_wrong_type         2 "Could not convert: --roads = many"
          COMMAND ${ADVROAD} stress --roads many --out out)
bad_input(malformed_test_fault      2 "--test-fault 'soon' must be FIRST,LAST"
          COMMAND ${ADVROAD} run ${CITY} --test-fault soon --out out)
bad_input(unknown_ego_driver        2 "--ego-driver 'human' \\(valid: controller, sumo\\)"
          COMMAND ${ADVROAD} run ${CITY} --ego-driver human --out out)
bad_input(fault_without_controller  2 "--ego-driver sumo leaves no controller to inject faults into"
          COMMAND ${ADVROAD} run ${CITY} --ego-driver sumo --test-fault 1,2 --out out)
bad_input(compare_negative_threads  2 "--threads -1 must be >= 1"
          COMMAND ${ADVROAD} compare ${PROJECT_SOURCE_DIR}/scenarios/city-fleet.yaml --shares 0,1 --threads=-1 --out out)
set_tests_properties(bad_input.truncated_kernel bad_input.kernel_sidecar_mismatch bad_input.kernel_without_sidecar
                     bad_input.nn_wrong_layer_shapes_plot PROPERTIES FIXTURES_REQUIRED bad_kernels)
