#!/usr/bin/env bash
# bench_startup.sh ADVROAD [RUNS]
# The start-up of advroad's subcommands (a benchmark, not a test): the mean wall time
# and CPU time of RUNS (default 50) runs of each command below, and the number of
# shared libraries it loads. Every run of a subcommand pays this, e.g. each run
# `advroad compare` starts.
set -eu
advroad=$1 runs=${2:-50}
commands=("--help" "kernel --help" "stress --help" "plot --help" "run --help")
printf '%-22s %10s %10s %10s\n' command "wall [ms]" "cpu [ms]" libraries
for args in "${commands[@]}"; do
  # shellcheck disable=SC2086
  libs=$(LD_DEBUG=libs "$advroad" $args 2>&1 >/dev/null | grep -Eo 'calling init: [^ ]+' | sort -u | wc -l)
  times=$( { TIMEFORMAT='%R %U %S'; time (for ((i = 0; i < runs; ++i)); do "$advroad" $args >/dev/null 2>&1; done); } 2>&1)
  read -r wall user sys <<<"$times"
  printf '%-22s %10.1f %10.1f %10d\n' "advroad $args" "$(bc -l <<<"1000 * $wall / $runs")" \
    "$(bc -l <<<"1000 * ($user + $sys) / $runs")" "$libs"
done
