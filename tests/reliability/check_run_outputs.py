#!/usr/bin/env python3
"""check_run_outputs.py RUN_DIR [--fcd] [KEY OP VALUE ...]

Checks the outputs of an `advroad run` that may have ended early:
  - metrics.json parses and satisfies every KEY OP VALUE (VALUE: a number, true,
    false, or a string compared with == / !=), e.g. outcome == ego_removed;
  - log.csv has a header and one row per control step (metrics' sim_time_s / 0.05);
  - with --fcd: fcd.xml is complete, well-formed XML whose root <fcd-export> is
    closed (SUMO was closed properly), with the ego in it.
Prints every check; exits 1 on any failure."""
import csv
import json
import operator
import sys
import xml.etree.ElementTree as ET

OPS = {"==": operator.eq, "!=": operator.ne, ">": operator.gt, ">=": operator.ge, "<": operator.lt, "<=": operator.le}


def value_of(text):
    if text in ("true", "false"):
        return text == "true"
    try:
        return float(text)
    except ValueError:
        return text


def main(argv):
    run_dir, args = argv[1], argv[2:]
    check_fcd = "--fcd" in args
    args = [a for a in args if a != "--fcd"]
    failed = 0

    def report(ok, what):
        nonlocal failed
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {what}")

    with open(f"{run_dir}/metrics.json") as f:
        metrics = json.load(f)
    for key, op, text in zip(args[0::3], args[1::3], args[2::3]):
        got, want = metrics.get(key), value_of(text)
        comparable = isinstance(got, str) if isinstance(want, str) else got is not None and not isinstance(got, str)
        report(comparable and OPS[op](got, want), f"{key} = {got!r} (want {op} {text})")

    with open(f"{run_dir}/log.csv") as f:
        rows = list(csv.DictReader(f))
    steps = round(metrics["sim_time_s"] / 0.05)
    report(len(rows) == steps, f"log.csv has {len(rows)} rows, metrics say {steps} steps")

    if check_fcd:
        try:
            root = ET.parse(f"{run_dir}/fcd.xml").getroot()
            times = root.findall("timestep")
            ego_seen = any(v.get("id") == metrics.get("ego_id", "ego") for t in times for v in t.findall("vehicle"))
            report(root.tag == "fcd-export", f"fcd.xml is well-formed, root <{root.tag}> closed, {len(times)} time steps")
            report(ego_seen, "the ego is in fcd.xml")
            last = float(times[-1].get("time")) if times else -1.0
            report(last > 0, f"fcd.xml ends at t = {last} s")
        except ET.ParseError as e:
            report(False, f"fcd.xml is not well-formed (SUMO not closed?): {e}")
    if failed:
        print(json.dumps(metrics, indent=1))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
