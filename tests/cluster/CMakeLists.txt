# Cluster runs (tools/advroad/shard.hpp): --shard I/N slices merged by advroad merge
# write what one run writes; bad shard options and bad merges; a Slurm job array on a
# one-node Slurm cluster started on this machine (label slurm).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(ADVROAD $<TARGET_FILE:advroad>)
set(CLUSTER ${CMAKE_CURRENT_BINARY_DIR})
set(CHECK_SHARDS ${CMAKE_CURRENT_SOURCE_DIR}/check_shards.sh)
set(EXPECT_BAD ${PROJECT_SOURCE_DIR}/tests/reliability/expect_bad_input.sh)
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad)

# --- One run against its shards merged ----------------------------------------------
# stress: 3 roads x 2 variants in 4 shards (one of them gets a single case).
add_test(NAME cluster.shards.stress
         COMMAND ${CHECK_SHARDS} ${CLUSTER}/stress 4 -- ${ADVROAD} stress --roads 3 --variants dd-adaptive,none --length 55
                 --run-up 10 --horizon-s 2 --seed 1 --jobs 2)
set_tests_properties(cluster.shards.stress PROPERTIES LABELS "cluster;cli" PROCESSORS 2 TIMEOUT 600)
# falsify: 3 restarts in 4 shards (restarts 0, 1, 2 and a shard without one).
add_test(NAME cluster.shards.falsify
         COMMAND ${CHECK_SHARDS} ${CLUSTER}/falsify 4 -- ${ADVROAD} falsify --space road --budget 6 --jobs 3 --variant dd-adaptive
                 --horizon-s 2 --hold-min 3 --hold-max 6 --time-limit 8 --seed 3)
set_tests_properties(cluster.shards.falsify PROPERTIES LABELS "cluster;cli" PROCESSORS 2 TIMEOUT 600)

# The city road's first bend (as tests/gate's compare), for compare and the Slurm test.
if(DEFINED ADVROAD_SUMO_NET_DIR AND NOT "plugin" IN_LIST ADVROAD_SKIP)
  advroad_write_city_first_bend(${CLUSTER}/city-short.yaml)
  # compare: 2 runs in 3 shards (one shard has none).
  add_test(NAME cluster.shards.compare
           COMMAND ${CHECK_SHARDS} ${CLUSTER}/compare 3 -- ${ADVROAD} compare ${CLUSTER}/city-short.yaml
                   --variants dd-adaptive@2,none@2 --jobs 2)
  set_tests_properties(cluster.shards.compare PROPERTIES LABELS "cluster;sumo;integration" PROCESSORS 2 TIMEOUT 600)

  # compare --shares (a fleet study: shares 0 and 1 for 20 simulated seconds) in 2
  # shards, and its table: a row per share, share 0 without a controlled vehicle.
  add_test(NAME cluster.shards.compare_shares
           COMMAND ${CHECK_SHARDS} ${CLUSTER}/shares 2 -- ${ADVROAD} compare
                   ${PROJECT_SOURCE_DIR}/tests/plugin/fleet/city-fleet-brief.yaml --shares 0,1 --jobs 2)
  set_tests_properties(cluster.shards.compare_shares PROPERTIES LABELS "cluster;sumo;integration;fleet" PROCESSORS 2
                       TIMEOUT 900 FIXTURES_SETUP share_study)
  add_test(NAME cluster.shards.compare_shares.table
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_share_table.py ${CLUSTER}/shares/single
                   city-fleet-brief 0,1)
  set_tests_properties(cluster.shards.compare_shares.table PROPERTIES LABELS "cluster;sumo;integration;fleet" FIXTURES_REQUIRED share_study)

  # A 4-task Slurm array of a 4-run compare and its dependent merge (tools/slurm/compare.sbatch)
  # on slurmctld + slurmd started here; skipped (77) where Slurm cannot start.
  add_test(NAME cluster.slurm.compare
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_compare.sh ${ADVROAD} ${CLUSTER}/city-short.yaml ${CLUSTER}/slurm)
  set_tests_properties(cluster.slurm.compare PROPERTIES LABELS "cluster;slurm;sumo;integration" PROCESSORS 2 TIMEOUT 400
                       SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# --- Bad input: one line, exit 2, nothing written -----------------------------------
function(cluster_bad name pattern)
  add_test(NAME cluster.bad.${name} COMMAND ${EXPECT_BAD} ${CLUSTER}/bad/${name} 2 ${pattern} -- ${ARGN})
  set_tests_properties(cluster.bad.${name} PROPERTIES LABELS "cluster;cli;bad_input" ENVIRONMENT_MODIFICATION
                       "SLURM_ARRAY_TASK_ID=unset:;SLURM_ARRAY_TASK_COUNT=unset:;SLURM_ARRAY_TASK_MIN=unset:")
endfunction()
set(STRESS ${ADVROAD} stress --roads 2 --out out)
cluster_bad(shard_index_too_large "--shard 4/4: shard 4 does not exist, I must be less than N = 4" ${STRESS} --shard 4/4)
cluster_bad(shard_no_shards "--shard 0/0: the number of shards N must be at least 1" ${STRESS} --shard 0/0)
cluster_bad(shard_malformed "--shard '1of4' must be I/N" ${STRESS} --shard 1of4)
cluster_bad(shard_negative "--shard '-1/4' must be I/N" ${STRESS} --shard=-1/4)
cluster_bad(shard_slurm_outside_slurm "--shard slurm: SLURM_ARRAY_TASK_ID is not set" ${STRESS} --shard slurm)
cluster_bad(shard_falsify "--shard 2/2: shard 2 does not exist" ${ADVROAD} falsify --budget 4 --out out --shard 2/2)
if(TARGET advroad-run)
  cluster_bad(shard_compare "--shard 3/1: shard 3 does not exist" ${ADVROAD} compare ${PROJECT_SOURCE_DIR}/scenarios/city.yaml
              --variants dd-adaptive@2 --out out --shard 3/1)
endif()
cluster_bad(merge_other_seed "seed2/shard-1-of-2 has seed 2, .*seed1/shard-0-of-2 seed 1: not one job"
            ${ADVROAD} merge ${BAD}/seed1/shard-0-of-2 ${BAD}/seed2/shard-1-of-2 --out out)
cluster_bad(merge_other_job "other-args/shard-1-of-2 is a shard of another job than .*seed1/shard-0-of-2"
            ${ADVROAD} merge ${BAD}/seed1/shard-0-of-2 ${BAD}/other-args/shard-1-of-2 --out out)
cluster_bad(merge_other_command "falsify/shard-1-of-2 is a shard of advroad falsify, .* of advroad stress: not one job"
            ${ADVROAD} merge ${BAD}/seed1/shard-0-of-2 ${BAD}/falsify/shard-1-of-2 --out out)
cluster_bad(merge_other_split "three/shard-1-of-3 is shard 1/3, .*shard-0-of-2 shard 0/2: not one split"
            ${ADVROAD} merge ${BAD}/seed1/shard-0-of-2 ${BAD}/three/shard-1-of-3 --out out)
cluster_bad(merge_other_source "other-source/shard-1-of-2 was built from source 5d6e7f8-dirty, .*seed1/shard-0-of-2 from 1a2b3c4: not one program"
            ${ADVROAD} merge ${BAD}/seed1/shard-0-of-2 ${BAD}/other-source/shard-1-of-2 --out out)
cluster_bad(merge_missing_shard "shard 1/2 of advroad stress is missing"
            ${ADVROAD} merge ${BAD}/seed1/shard-0-of-2 --out out)
cluster_bad(merge_shard_twice "shard-1-of-2 and .*shard-1-of-2 are both shard 1/2"
            ${ADVROAD} merge ${BAD}/seed1 ${BAD}/seed1/shard-1-of-2 --out out)
cluster_bad(merge_not_a_shard "nowhere: no such folder" ${ADVROAD} merge nowhere --out out)
cluster_bad(merge_ran_elsewhere "the shards ran in /nonexistent-shard-cwd, which is not a folder here"
            ${ADVROAD} merge ${BAD}/seed1 --out out)
