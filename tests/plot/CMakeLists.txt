advroad_add_test(test_plot SOURCES test_plot.cpp test_fleet_plots.cpp LIBS advroad_plot LABELS plot)

# `advroad plot` as a user runs it: the files it writes, exit codes and one-line
# errors. The inputs come from make_plot_fixtures (a setup fixture). Each case
# costs a start of advroad (~1 s: libsumo, libtorch), so only the essential ones.
add_executable(make_plot_fixtures make_plot_fixtures.cpp)
target_link_libraries(make_plot_fixtures PRIVATE advroad_plot)
set(PLOT_WORK ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
add_test(NAME plot_cli.fixtures COMMAND make_plot_fixtures ${PLOT_WORK})
set_tests_properties(plot_cli.fixtures PROPERTIES FIXTURES_SETUP plot_cli LABELS "plot;cli")

set(EXPECT ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.sh)
set(ADVROAD $<TARGET_FILE:advroad>)
function(plot_case name code pattern)
  add_test(NAME plot_cli.${name} COMMAND ${EXPECT} ${code} "${pattern}" -- ${ARGN} WORKING_DIRECTORY ${PLOT_WORK})
  set_tests_properties(plot_cli.${name} PROPERTIES FIXTURES_REQUIRED plot_cli LABELS "plot;cli")
endfunction()

plot_case(kernel 0 "^k.png" ${ADVROAD} plot kernel k.bin --out k.png --v 1.0)
plot_case(kernel_v_out_of_range 2 "outside the speed axis" ${ADVROAD} plot kernel k.bin --out k.png --v 99)
plot_case(kernel_missing 2 "nope.bin: kernel file not found" ${ADVROAD} plot kernel nope.bin --out k.png)
plot_case(kernel_truncated 2 "bad.bin: .*truncated" ${ADVROAD} plot kernel bad.bin --out k.png)
plot_case(kernel_unwritable 2 "/nonexistent-folder/k.png: folder .* does not exist" ${ADVROAD} plot kernel k.bin --out /nonexistent-folder/k.png)
plot_case(nn 0 "accuracy .* false positives" ${ADVROAD} plot nn net.json --kernel k.bin --out nn.png)
plot_case(nn_missing_model 2 "nope.json" ${ADVROAD} plot nn nope.json --kernel k.bin --out nn.png)
plot_case(run 0 "cmp_speed.png" ${ADVROAD} plot run run_a run_b --out cmp)
plot_case(run_labels 0 "lab_lateral.png" ${ADVROAD} plot run run_a run_b --labels first,second --out lab)
plot_case(run_detail_default_label 0 "det_dd-adaptive___2_s/solve_time.png" ${ADVROAD} plot run run_a --out det --detail)
plot_case(run_labels_mismatch 2 "--labels has 1 labels for 2 runs" ${ADVROAD} plot run run_a run_b --labels x --out cmp)
plot_case(run_missing_dir 2 "nope: run folder not found" ${ADVROAD} plot run nope --out cmp)
plot_case(run_malformed_log 2 "bad_log/log.csv:202: expected [0-9]+ fields" ${ADVROAD} plot run bad_log --out cmp)
plot_case(run_unwritable 2 "does not exist" ${ADVROAD} plot run run_a --out /nonexistent-folder/cmp)
