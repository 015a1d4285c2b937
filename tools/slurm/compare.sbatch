#!/usr/bin/env bash
# advroad compare as a Slurm job array: one CPU per task, each task one shard of the
# runs (advroad compare ... --shard slurm --jobs 1), then one job that merges them
# once every task has ended well (sbatch --dependency=afterok). See docs/cluster.md.
#
# Run it as a script where sbatch works (a login node); it submits itself:
#   SCENARIOS="scenarios/city.yaml scenarios/country.yaml" OUT=$PWD/runs/compare TASKS=12 \
#     tools/slurm/compare.sbatch
# Settings (environment):
#   SCENARIOS  the scenario files (required; relative to the folder you submit from)
#   OUT        the output folder (required): OUT/shards/shard-<I>-of-<TASKS>/, OUT/merged/
#              (table.md, table.csv, plots, every run's folder), OUT/logs/ (Slurm's logs)
#   VARIANTS   --variants of advroad compare (default: its own, the paper's columns)
#   TASKS      array tasks (default 4); more tasks than runs leaves some tasks idle
#   ADVROAD    the advroad program (default: advroad on PATH)
#   SBATCH_ARGS  more sbatch options for both jobs, e.g. "--partition=short --account=me"
# The #SBATCH lines below are the tasks' defaults; edit them for your cluster.
#SBATCH --job-name=advroad-compare
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
set -euo pipefail
: "${SCENARIOS:?set SCENARIOS to the scenario files}" "${OUT:?set OUT to the output folder}"
ADVROAD=${ADVROAD:-advroad} VARIANTS=${VARIANTS:-} TASKS=${TASKS:-4}

if [[ -z ${SLURM_ARRAY_TASK_ID:-} && -z ${SLURM_JOB_ID:-} ]]; then
  # On the login node: the array, then the merge that waits for all of it.
  mkdir -p "$OUT/logs"
  read -r -a extra <<<"${SBATCH_ARGS:-}"
  array=$(sbatch --parsable "${extra[@]}" --array="0-$((TASKS - 1))" --output="$OUT/logs/%x-%A_%a.out" "$0")
  array=${array%%;*}
  merge_command=$(printf '%q ' "$ADVROAD" merge "$OUT/shards" --out "$OUT/merged")
  merge=$(sbatch --parsable "${extra[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes --job-name=advroad-merge \
    --ntasks=1 --cpus-per-task=1 --output="$OUT/logs/%x-%j.out" --wrap="$merge_command")
  echo "submitted: array job $array ($TASKS tasks), merge job ${merge%%;*} (after the array ends well)"
  echo "results: $OUT/merged/table.md"
  exit 0
fi

# One array task: its shard of the runs, one run at a time on its one CPU.
read -r -a scenarios <<<"$SCENARIOS"
variants=()
if [[ -n $VARIANTS ]]; then variants=(--variants "$VARIANTS"); fi
exec "$ADVROAD" compare "${scenarios[@]}" "${variants[@]}" --jobs 1 --shard slurm --out "$OUT/shards"
