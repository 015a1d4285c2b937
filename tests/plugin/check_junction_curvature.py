#!/usr/bin/env python3
"""check_junction_curvature.py LOG.csv JUNCTION KAPPA_MAX [--min-rows N]
Asserts that a run drove through junction JUNCTION (rows of log.csv on its internal
lanes, lane_id ':JUNCTION_...') and that the reference's |kappa| there stayed at most
KAPPA_MAX. Prints the range; exits 1 on failure."""
import argparse
import csv
import sys


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("log")
    parser.add_argument("junction")
    parser.add_argument("kappa_max", type=float)
    parser.add_argument("--min-rows", type=int, default=5)
    args = parser.parse_args()
    prefix = ":" + args.junction + "_"
    with open(args.log) as f:
        kappas = [float(r["kappa"]) for r in csv.DictReader(f) if r["lane_id"].startswith(prefix)]
    if len(kappas) < args.min_rows:
        print(f"FAIL {len(kappas)} rows on junction {args.junction}'s lanes (want >= {args.min_rows})")
        return 1
    worst = max(abs(k) for k in kappas)
    ok = worst <= args.kappa_max
    print(f"{'ok  ' if ok else 'FAIL'} {len(kappas)} rows in junction {args.junction}: |kappa| <= {worst:.4f} "
          f"(want <= {args.kappa_max})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
