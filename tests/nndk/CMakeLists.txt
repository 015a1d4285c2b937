# nndk-adaptive against dd-adaptive in the closed loop on the dynamic plant, with the
# committed network (no libtorch needed).
advroad_add_test(test_nndk_closed_loop SOURCES test_nndk_closed_loop.cpp LIBS advroad_sim LABELS nndk)
target_compile_definitions(test_nndk_closed_loop PRIVATE ADVROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# advroad nn-certify on a small instance (2 unseen kmax, a 21 x 17 x 27 grid, kernels in
# a private cache), then its output's structure and plausibility; bad input exits 2.
if(TARGET advroad)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(CERTIFY ${CMAKE_CURRENT_BINARY_DIR}/certify)
  set(MODEL ${PROJECT_SOURCE_DIR}/models/nndk_elu_3x16.json)
  set(EXPECT ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.sh)
  add_test(NAME nndk.certify.small
           COMMAND ${EXPECT} 0 "certify.json, certify.md, certify.png" -- $<TARGET_FILE:advroad> nn-certify ${MODEL}
                   --out ${CERTIFY}/small --kmax-count 2 --grid 21,17,27 --margin 0.9)
  add_test(NAME nndk.certify.small_output COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_certify.py
                                                  ${CERTIFY}/small 2 0.9)
  set_tests_properties(nndk.certify.small PROPERTIES LABELS "nndk;cli" ENVIRONMENT "ADVROAD_CACHE_DIR=${CERTIFY}/cache"
                                                     FIXTURES_SETUP certify_small)
  set_tests_properties(nndk.certify.small_output PROPERTIES LABELS "nndk;cli" FIXTURES_REQUIRED certify_small)
  add_test(NAME nndk.certify.bad_count
           COMMAND ${EXPECT} 2 "--kmax-count must be 1 to 200, got 0" -- $<TARGET_FILE:advroad> nn-certify ${MODEL}
                   --out ${CERTIFY}/bad --kmax-count 0)
  set_tests_properties(nndk.certify.bad_count PROPERTIES LABELS "nndk;cli")
endif()
