#!/usr/bin/env bash
# update_roundtrip.sh ADVROAD WORKDIR DATADIR
# advroad check --update: creates a baseline from a run (which then passes), updates
# an existing one keeping its rules and description, and refuses a run that breaks
# the absolute requirements (leaving the file as it was). A run folder stands for its
# metrics.json.
set -u
advroad=$1 work=$2 data=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

"$advroad" check --baseline new.json --update "$data/sample-run.json" || fail "--update did not create new.json"
grep -q '"must_be": true' new.json || fail "new.json lacks the rule completed must_be true"
"$advroad" check --baseline new.json "$data/sample-run.json" >/dev/null || fail "a new baseline rejects its own run"
mkdir run && cp "$data/sample-run.json" run/metrics.json
"$advroad" check --baseline new.json run >/dev/null || fail "a run folder does not stand for its metrics.json"

cp "$data/violated-baseline.json" kept.json
"$advroad" check --baseline kept.json --update "$data/sample-run.json" >/dev/null && fail "--update accepted a run below a hard bound (min)"
cmp -s kept.json "$data/violated-baseline.json" || fail "a refused --update changed the file"

cp "$data/sample-baseline.json" old.json
sed -i 's/"baseline": 0.16766,/"baseline": 0.3,/' old.json  # max_abs_d_m recorded as 0.3
"$advroad" check --baseline old.json --update "$data/sample-run.json" >/dev/null || fail "--update of an existing baseline failed"
grep -q '"baseline": 0.16766,' old.json || fail "--update did not rewrite max_abs_d_m's baseline"
grep -q 'sample-run.json passes' old.json || fail "--update dropped the description"

out=$("$advroad" check --baseline departure.json --update "$data/sample-departure.json")
code=$?
[[ $code == 1 ]] || fail "--update from a run that left the road: exit $code, expected 1: $out"
grep -q "REGRESSION completed false, must be true" <<<"$out" || fail "the refusal does not name completed: $out"
[[ ! -e departure.json ]] || fail "a refused --update wrote departure.json"
echo "ok: --update creates, keeps rules, refuses what breaks must_be/min/max"
