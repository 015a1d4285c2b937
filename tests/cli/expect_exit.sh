#!/usr/bin/env bash
# expect_exit.sh CODE PATTERN -- COMMAND...
# Runs COMMAND, passes when it exits with CODE and its stderr+stdout match PATTERN
# (an extended regex) and the error is a single line when CODE is 2.
set -u
code=$1 pattern=$2
shift 3
output=$("$@" 2>&1)
got=$?
if [[ $got != "$code" ]]; then
  echo "expected exit $code, got $got: $output"
  exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$output"; then
  echo "output does not match /$pattern/: $output"
  exit 1
fi
if [[ $code == 2 ]] && (( $(grep -c 'error' <<<"$output") != 1 )); then
  echo "expected a single error line: $output"
  exit 1
fi
echo "ok: exit $got, $(head -c 200 <<<"$output")"
