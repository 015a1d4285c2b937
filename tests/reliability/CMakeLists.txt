# Reliability (issue #7): the safety guarantee under stress, bad input, injected faults.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(ADVROAD $<TARGET_FILE:advroad>)
set(REL ${CMAKE_CURRENT_BINARY_DIR})
set(NETWORK ${PROJECT_SOURCE_DIR}/models/nndk_elu_3x16.json)

# --- Stress test of the guarantee ----------------------------------------------------
# Short random adversarial roads (10 m run-up, then 45 m of curvature at up to
# kmax = 0.05 1/m, changing at the steering-rate bound), 2 s horizon, the same road
# family (seed 1) for every variant: road i is the same road in each run below.
# The variants with a discriminating terminal set must drive every road without a
# departure and without ever running out of fallback plans; `none` must fail.
# Road counts, from the measured wall time of these runs (idle machine, Release, 2
# jobs): dd-adaptive + dd-fixed 302 s for 400 runs (~1.5 s CPU per run), so 200
# roads; nndk-adaptive 49 s for 50 (~1.9 s; some network solves fail and are
# repeated with Z_DD), 50 roads to keep CI under its budget; none 39 s for 20
# (~3.9 s, most of it in the failing solves before it leaves the road).
set(STRESS_ROADS --length 55 --run-up 10 --horizon-s 2 --seed 1 --jobs 2)
set(CHECK_STRESS ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_stress.py)

# stress_case(NAME ROADS VARIANTS CHECK...): the stress run, then its check of stress.json.
function(stress_case name roads variants)
  add_test(NAME stress.${name}
           COMMAND ${ADVROAD} stress --roads ${roads} --variants ${variants} --network ${NETWORK} ${STRESS_ROADS}
                   --out ${REL}/stress/${name})
  add_test(NAME stress.${name}.check COMMAND ${CHECK_STRESS} ${REL}/stress/${name}/stress.json ${ARGN})
  set_tests_properties(stress.${name} PROPERTIES LABELS "stress;slow" PROCESSORS 2 TIMEOUT 2400
                       FIXTURES_SETUP stress_${name})
  set_tests_properties(stress.${name}.check PROPERTIES LABELS "stress;slow" FIXTURES_REQUIRED stress_${name})
endfunction()

stress_case(discriminating_domain 200 dd-adaptive,dd-fixed --safe dd-adaptive,dd-fixed)
stress_case(nndk 50 nndk-adaptive --safe nndk-adaptive)
stress_case(no_terminal_set 20 none --fails none)

# The adversarial leader (issue 17): on every road a car ahead that brakes at random
# times at up to b_L = 9 m/s^2 and stops; dd-envelope, whose envelope stops before the
# leader's worst-case stopping point, must complete every road with 0 collisions and 0
# departures. Longer roads than above (the leader's stop and stand take their time).
add_test(NAME stress.leader
         COMMAND ${ADVROAD} stress --roads 6 --variants dd-envelope --leader --length 120 --run-up 10 --horizon-s 2 --seed 1
                 --jobs 2 --logs --out ${REL}/stress/leader)
add_test(NAME stress.leader.check COMMAND ${CHECK_STRESS} ${REL}/stress/leader/stress.json --safe dd-envelope --logs)
set_tests_properties(stress.leader PROPERTIES LABELS "stress;slow" PROCESSORS 2 TIMEOUT 2400 FIXTURES_SETUP stress_leader)
set_tests_properties(stress.leader.check PROPERTIES LABELS "stress;slow" FIXTURES_REQUIRED stress_leader)

include(${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.cmake)

# --- advroad falsify (issue #19) -------------------------------------------------------
# A tiny budget on short roads: falsify.json's fields, the worst against the
# best-so-far curve, `stress --replay` of the worst case bit for bit, bad input.
add_test(NAME falsify.smoke COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_falsify.py ${ADVROAD}
                                    ${REL}/falsify)
set_tests_properties(falsify.smoke PROPERTIES LABELS "falsify;reliability" PROCESSORS 2 TIMEOUT 900)
