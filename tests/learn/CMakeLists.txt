# The MPC adapter of the network (no libtorch).
if(TARGET advroad_mpc)
  advroad_add_test(test_nndk_terminal SOURCES test_nndk_terminal.cpp LIBS advroad_mpc LABELS learn)
endif()

# NNDK training tests; they need libtorch (advroad_learn exists only with it).
if(NOT TARGET advroad_learn)
  message(STATUS "advroad: tests/learn skipped (no libtorch)")
  return()
endif()

advroad_add_test(test_learn SOURCES test_torch_inference.cpp test_training.cpp LIBS advroad_learn nlohmann_json::nlohmann_json LABELS learn)
# One label only: gtest_discover_tests would split a list of labels into properties.
advroad_add_test(test_learn_reproduce SOURCES test_reproduce.cpp LIBS advroad_learn nlohmann_json::nlohmann_json LABELS slow)
target_compile_definitions(test_learn_reproduce PRIVATE ADVROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command line: a short run through the kernel cache (a private cache folder),
# and bad input answered with exit code 2 and one error line.
if(TARGET advroad)
  set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
  file(MAKE_DIRECTORY ${WORK} ${WORK}/small)
  set(EXPECT ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.sh)
  set(SMALL ${CMAKE_CURRENT_SOURCE_DIR}/small_nn.yaml)
  function(learn_cli name code pattern)
    add_test(NAME learn.cli.${name} COMMAND ${EXPECT} ${code} "${pattern}" -- $<TARGET_FILE:advroad> ${ARGN} WORKING_DIRECTORY ${WORK})
    set_tests_properties(learn.cli.${name} PROPERTIES LABELS "learn;cli" ENVIRONMENT "ADVROAD_CACHE_DIR=${WORK}/cache")
  endfunction()
  learn_cli(train_small 0 "model -> small/model.json, metrics -> small/metrics.json" train --config ${SMALL} --out small/model.json)
  set_tests_properties(learn.cli.train_small PROPERTIES FIXTURES_SETUP small_model)
  add_test(NAME learn.cli.train_small_files COMMAND ${CMAKE_COMMAND} -E cat ${WORK}/small/model.json ${WORK}/small/metrics.json)
  set_tests_properties(learn.cli.train_small_files PROPERTIES LABELS "learn;cli" FIXTURES_REQUIRED small_model
                       PASS_REGULAR_EXPRESSION "\"format\": \"advroad-nndk\".*\"false_positive\"")
  learn_cli(train_no_out 2 "needs --out" train --config ${SMALL})
  learn_cli(train_missing_config 2 "nope.yaml: file not found" train --config nope.yaml --out m.json)
  learn_cli(train_missing_kernels 2 "kernel folder not found" train --config ${SMALL} --kernels /nonexistent --out m.json)
  learn_cli(train_bad_folder 2 "does not exist" train --config ${SMALL} --out /nonexistent-folder/m.json)
  learn_cli(train_ablation_no_dir 2 "needs --out-dir" train --ablation --config ${SMALL})
endif()
