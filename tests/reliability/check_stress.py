#!/usr/bin/env python3
"""Checks a stress.json of `advroad stress` against the safety guarantee.

  check_stress.py STRESS_JSON --safe VARIANT[,VARIANT...]
      every run of these variants completed its road with 0 road departures,
      0 fail-safe steps (steps where no fallback plan was left) and, with a leader
      (stress --leader), 0 collisions; every road of the file ran for each of them,
      without errors.
  check_stress.py STRESS_JSON --safe ... --logs
      also: each of those runs wrote its per-step log (stress --logs) with one row per
      step of its run.
  check_stress.py STRESS_JSON --fails VARIANT
      the variant (no terminal set at a short horizon) leaves the road or runs out of
      fallback plans on at least one road.
"""
import argparse
import csv
import json
import os
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("stress_json")
    parser.add_argument("--safe", default="", help="comma-separated variants that must be safe on every road")
    parser.add_argument("--fails", default="", help="comma-separated variants that must fail on some road")
    parser.add_argument("--logs", action="store_true", help="the --safe runs' logs/<variant>-road-<road>/log.csv exist")
    args = parser.parse_args()
    with open(args.stress_json) as f:
        data = json.load(f)
    problems = []
    if data["errors"]:
        problems += [f"error: {e}" for e in data["errors"]]
    runs = data["runs"]
    roads = data["roads"]
    for variant in filter(None, args.safe.split(",")):
        mine = [r for r in runs if r["variant"] == variant]
        if len(mine) != roads:
            problems.append(f"{variant}: {len(mine)} runs, expected one per road ({roads})")
        for r in mine:
            bad = []
            if r["road_departures"] != 0:
                bad.append(f"{r['road_departures']} road departure(s)")
            if r["failsafe_steps"] != 0:
                bad.append(f"{r['failsafe_steps']} fail-safe step(s)")
            if r.get("collisions", 0) != 0:
                bad.append(f"a collision with the leader (min gap {r['min_gap_m']:.3f} m)")
            if not r["completed"]:
                bad.append(f"did not complete ({r['end']})")
            if args.logs:
                log = os.path.join(os.path.dirname(args.stress_json), "logs", f"{variant}-road-{r['road']}", "log.csv")
                try:
                    with open(log) as f:
                        rows = list(csv.DictReader(f))
                    if not rows or any("fallback" not in row for row in rows):
                        bad.append(f"{log} has no steps")
                    elif sum(row["fallback"] != "none" for row in rows) != r["fallback_steps"]:
                        bad.append(f"{log}: its fallback steps differ from stress.json's {r['fallback_steps']}")
                except OSError as e:
                    bad.append(f"no log: {e}")
            if bad:
                problems.append(f"{variant} road {r['road']}: " + ", ".join(bad) +
                                f" (min edge margin {r['min_edge_margin_m']:.3f} m, fallback steps {r['fallback_steps']})")
        fallbacks = sum(r["fallback_steps"] for r in mine)
        margin = min((r["min_edge_margin_m"] for r in mine), default=float("nan"))
        gaps = [r["min_gap_m"] for r in mine if r.get("leader")]
        gap = f", min gap to the leader {min(gaps):.3f} m" if gaps else ""
        print(f"{variant}: {len(mine)} roads, min edge margin {margin:.3f} m, fallback steps {fallbacks}{gap}")
    for variant in filter(None, args.fails.split(",")):
        mine = [r for r in runs if r["variant"] == variant]
        failing = [r for r in mine if r["road_departures"] > 0 or r["failsafe_steps"] > 0]
        print(f"{variant}: {len(failing)} of {len(mine)} roads with a departure or fail-safe steps")
        if not failing:
            problems.append(f"{variant}: expected failures, but all {len(mine)} roads were driven safely")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
