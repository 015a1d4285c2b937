#!/usr/bin/env bash
# check_shards.sh WORK N -- ADVROAD COMMAND ARGS...
# Runs `ADVROAD COMMAND ARGS --out WORK/single` once, then as N shards
# (--shard I/N --out WORK/shards, one after the other), merges them with
# `advroad merge WORK/shards --out WORK/merged` and checks that the merged folder holds
# what the single run wrote, but for wall-clock figures (same_outputs.py).
set -u
work=$1 n=$2
shift 3
advroad=$1
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
"$@" --out "$work/single" >"$work/single.log" 2>&1 || fail "the single run exited $?: $(tail -3 "$work/single.log")"
for ((i = 0; i < n; i++)); do
  "$@" --shard "$i/$n" --out "$work/shards" >"$work/shard-$i.log" 2>&1 || fail "shard $i/$n exited $?: $(tail -3 "$work/shard-$i.log")"
  [[ -s $work/shards/shard-$i-of-$n/shard.json ]] || fail "shard $i/$n wrote no shard.json"
done
"$advroad" merge "$work/shards" --out "$work/merged" >"$work/merge.log" 2>&1 || fail "merge exited $?: $(tail -3 "$work/merge.log")"
python3 "$here/same_outputs.py" "$work/single" "$work/merged"
