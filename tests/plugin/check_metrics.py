#!/usr/bin/env python3
"""check_metrics.py METRICS.json KEY OP VALUE [KEY OP VALUE ...]
Asserts metrics of a run, e.g. completed == true road_departures == 0
background_vehicles '>' 0. Prints every check; exits 1 on any failure."""
import json
import operator
import sys

OPS = {"==": operator.eq, "!=": operator.ne, ">": operator.gt, ">=": operator.ge, "<": operator.lt, "<=": operator.le}


def parse(text):
    return {"true": True, "false": False}.get(text, None) if text in ("true", "false") else float(text)


def main(argv):
    args = argv[2:]
    # A check lost to the shell (an unquoted '>' in `sh -c` is a redirection) must not
    # pass silently: every check is a whole KEY OP VALUE triple with a known OP.
    if len(argv) < 2 or len(args) % 3 or any(op not in OPS for op in args[1::3]):
        print(f"check_metrics.py: expected METRICS.json and KEY OP VALUE triples (OP one of {' '.join(OPS)}), "
              f"got {argv[1:]}", file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        metrics = json.load(f)
    failed = 0
    for key, op, value in zip(args[0::3], args[1::3], args[2::3]):
        got = metrics.get(key)
        ok = got is not None and OPS[op](got, parse(value))
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {key} = {got} (want {op} {value})")
    if failed:
        print(json.dumps(metrics, indent=1))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
