#!/usr/bin/env bash
# expect_bad_input.sh DIR CODE PATTERN [--touch FILE]... -- COMMAND...
# Runs COMMAND in the fresh folder DIR (made empty first; --touch FILE creates FILE
# there before the run, e.g. a file in the way of an output folder). Passes when
#  - COMMAND exits with CODE,
#  - its whole output (stdout + stderr) is one line, matching PATTERN (extended regex),
#  - nothing was written: DIR holds exactly what it held before the run (no output
#    folder, no partial file, no staging folder).
set -u
dir=$1 code=$2 pattern=$3
shift 3
rm -rf "$dir" && mkdir -p "$dir" || exit 1
while [[ $1 == --touch ]]; do
  : >"$dir/$2"
  shift 2
done
shift  # --
command=("$@")
before=$(cd "$dir" && find . | sort)
output=$(cd "$dir" && "$@" 2>&1)
got=$?
after=$(cd "$dir" && find . | sort)
fail() {
  echo "FAIL: $*"
  echo "command: ${command[*]}"
  echo "output: $output"
  exit 1
}
[[ $got == "$code" ]] || fail "expected exit $code, got $got"
lines=$(grep -c '' <<<"$output")
[[ $lines == 1 ]] || fail "expected a one-line message, got $lines lines"
grep -Eq -- "$pattern" <<<"$output" || fail "the message does not match /$pattern/"
[[ $before == "$after" ]] || fail "files were written: $(comm -13 <(echo "$before") <(echo "$after") | tr '\n' ' ')"
echo "ok: exit $got: $output"
