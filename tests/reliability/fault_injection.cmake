# Fault injection through `advroad run` (the FaultPolicy of plugin/cosim.hpp, from the
# hidden options --test-fault and --test-remove-ego-at). With the fake SUMO:
# tests/plugin/test_cosim.cpp; the closed loop without SUMO: tests/sim/test_closed_loop.cpp.
set(EXPECT_EXIT ${PROJECT_SOURCE_DIR}/tests/cli/expect_exit.sh)
set(CHECK_RUN ${CMAKE_CURRENT_SOURCE_DIR}/check_run_outputs.py)
set(FAULT_RUNS ${REL}/fault_runs)

# Ipopt fails (iteration limit 0) at control steps 300..359 of the city run (t = 15
# to 18 s, 60 steps): all 60 follow the backup manoeuvre, the first 40 (N) counted
# as plan-backup, the other 20 as fail-safe steps; then the solver takes over again.
# The car stays on the road, the run completes, and metrics.json counts every
# fallback step.
add_test(NAME fault.ipopt_failures.run
         COMMAND ${ADVROAD} run ${CITY} --test-fault 300,359,0 --out ${FAULT_RUNS}/ipopt-failures)
add_test(NAME fault.ipopt_failures.check
         COMMAND ${Python3_EXECUTABLE} ${CHECK_RUN} ${FAULT_RUNS}/ipopt-failures --fcd outcome == completed
                 road_departures == 0 fallback_steps == 60 failsafe_steps == 20 plan_backup_steps == 40
                 collisions == 0)
set_tests_properties(fault.ipopt_failures.run PROPERTIES LABELS "reliability;fault;sumo" TIMEOUT 900
                     FIXTURES_SETUP fault_ipopt)
set_tests_properties(fault.ipopt_failures.check PROPERTIES LABELS "reliability;fault;sumo" FIXTURES_REQUIRED fault_ipopt)

# The ego removed from SUMO at t = 20 s: the run ends cleanly with exit 1 (failed),
# metrics.json says why, log.csv holds every step up to then, and SUMO was closed
# (fcd.xml complete and well-formed).
add_test(NAME fault.ego_removed.run
         COMMAND ${EXPECT_EXIT} 1 "ego_removed: SUMO removed the ego at t = 20" --
                 ${ADVROAD} run ${CITY} --test-remove-ego-at 20 --out ${FAULT_RUNS}/ego-removed)
add_test(NAME fault.ego_removed.check
         COMMAND ${Python3_EXECUTABLE} ${CHECK_RUN} ${FAULT_RUNS}/ego-removed --fcd outcome == ego_removed
                 completed == false road_departures == 0 sim_time_s > 19 sim_time_s < 21)
set_tests_properties(fault.ego_removed.run PROPERTIES LABELS "reliability;fault;sumo" TIMEOUT 600
                     FIXTURES_SETUP fault_ego_removed)
set_tests_properties(fault.ego_removed.check PROPERTIES LABELS "reliability;fault;sumo" FIXTURES_REQUIRED fault_ego_removed)

# The same through TraCI: an external sumo process must be closed as well.
add_test(NAME fault.ego_removed.traci.run
         COMMAND ${EXPECT_EXIT} 1 "ego_removed: SUMO removed the ego at t = 10" --
                 ${ADVROAD} run ${CITY} --test-remove-ego-at 10 --sumo-mode traci --out ${FAULT_RUNS}/ego-removed-traci)
add_test(NAME fault.ego_removed.traci.check
         COMMAND ${Python3_EXECUTABLE} ${CHECK_RUN} ${FAULT_RUNS}/ego-removed-traci --fcd outcome == ego_removed
                 completed == false sim_time_s > 9 sim_time_s < 11)
set_tests_properties(fault.ego_removed.traci.run PROPERTIES LABELS "reliability;fault;sumo;traci" TIMEOUT 600
                     FIXTURES_SETUP fault_ego_removed_traci)
set_tests_properties(fault.ego_removed.traci.check PROPERTIES LABELS "reliability;fault;sumo;traci"
                     FIXTURES_REQUIRED fault_ego_removed_traci)
