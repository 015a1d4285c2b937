#!/usr/bin/env python3
"""End-to-end check of `advroad falsify` with a tiny budget.

  check_falsify.py ADVROAD WORKDIR

- road space (20 evaluations, 2 restarts) and reactive space (8 evaluations, 1
  restart), dd-adaptive at 2 s on short roads: falsify.json has its fields, counts
  that add up, the worst no better than the best-so-far curve's last value, and the
  worst case file replayed by `advroad stress --replay` gives the worst's margin
  exactly (the JSON numbers round-trip every bit); an infeasible start ends after
  its first step;
- leader space (6 evaluations, 1 restart): the same, and its collisions counted;
- bad input (unknown space or variant, budget or jobs <= 0, a leader deceleration 0): one error line, exit 2,
  and no output folder.
"""
import json
import os
import shutil
import subprocess
import sys

SHORT = ["--variant", "dd-adaptive", "--horizon-s", "2", "--hold-min", "3", "--hold-max", "6",
         "--time-limit", "8", "--seed", "3"]
FIELDS = ["evaluations", "departures", "collisions", "start_infeasible", "worst", "best_so_far", "runs", "errors"]


def falsify(advroad, out, space, budget, jobs, problems, extra=()):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [advroad, "falsify", "--space", space, "--budget", str(budget), "--jobs", str(jobs), "--out", out] + SHORT + list(extra)
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        problems.append(f"{space}: exit {run.returncode}: {run.stderr[-2000:]}")
        return
    with open(os.path.join(out, "falsify.json")) as f:
        data = json.load(f)
    for key in FIELDS:
        if key not in data:
            problems.append(f"{space}: falsify.json has no '{key}'")
    if problems:
        return
    if data["evaluations"] != budget or len(data["runs"]) != budget or len(data["best_so_far"]) != budget:
        problems.append(f"{space}: {data['evaluations']} evaluations, {len(data['runs'])} runs, "
                        f"{len(data['best_so_far'])} curve points for a budget of {budget}")
    curve = data["best_so_far"]
    if any(b > a for a, b in zip(curve, curve[1:])):
        problems.append(f"{space}: the best-so-far curve rises: {curve}")
    worst = data["worst"]
    if worst["objective"] > curve[-1]:
        problems.append(f"{space}: worst {worst['objective']} is better than the curve's last value {curve[-1]}")
    if min(r["objective"] for r in data["runs"]) != worst["objective"]:
        problems.append(f"{space}: worst {worst['objective']} is not the smallest objective of the runs")
    valid = [r for r in data["runs"] if r["valid"]]
    departures = sum(1 for r in valid if r["outcome"]["road_departures"] > 0)
    if departures != data["departures"]:
        problems.append(f"{space}: {data['departures']} departures reported, {departures} in the runs")
    # An infeasible start ends after its first step: never driven on.
    for r in data["runs"]:
        if not r["valid"] and "outcome" in r and r["outcome"]["end"] != "start_infeasible":
            problems.append(f"{space}: an infeasible start ran on to {r['outcome']['end']}")
    collisions = sum(1 for r in valid if r["outcome"]["collisions"] > 0)
    if collisions != data["collisions"]:
        problems.append(f"{space}: {data['collisions']} collisions reported, {collisions} in the runs")
    if space == "leader" and valid and not all(r["objective"] <= r["outcome"]["min_gap_m"] for r in valid):
        problems.append(f"{space}: an objective above its run's gap to the leader")
    for key in ["fallback_steps", "failsafe_steps", "terminal_relaxed_steps", "candidate_infeasible_steps"]:
        if key not in worst.get("outcome", {}):
            problems.append(f"{space}: the worst has no count {key}")
    if not worst["replay_exact"] or data["errors"]:
        problems.append(f"{space}: the falsifier's own replay: {worst['replay_margin_m']} vs {worst['objective']}, "
                        f"errors {data['errors']}")
    for png in ["progress.png", "worst/road.png", "worst/speed.png", "worst/lateral.png"]:
        if not os.path.getsize(os.path.join(out, png)) > 0:
            problems.append(f"{space}: {png} missing")
    case = os.path.join(out, "worst_case.json")
    replay = subprocess.run([advroad, "stress", "--replay", case], capture_output=True, text=True)
    if replay.returncode not in (0, 1):
        problems.append(f"{space}: stress --replay exit {replay.returncode}: {replay.stderr[-2000:]}")
        return
    outcome = json.loads(replay.stdout.strip().splitlines()[-1])
    if worst["valid"] and outcome["road_margin_m"] != worst["margin_m"]:
        problems.append(f"{space}: stress --replay margin {outcome['road_margin_m']!r} != worst {worst['margin_m']!r}")
    if outcome != worst["outcome"]:
        problems.append(f"{space}: stress --replay outcome {outcome} != worst {worst['outcome']}")
    print(f"{space}: {budget} evaluations, worst margin {worst['margin_m']}, replayed exactly")


def bad_input(advroad, work, problems):
    cases = {
        "unknown space": ["--space", "leaderboard"],
        "unknown variant": ["--variant", "dd-nothing"],
        "budget 0": ["--budget", "0"],
        "jobs 0": ["--jobs", "0"],
        "budget -3": ["--budget", "-3"],
        "leader decel 0": ["--space", "leader", "--leader-decel", "0"],
    }
    for name, args in cases.items():
        out = os.path.join(work, "bad")
        shutil.rmtree(out, ignore_errors=True)
        base = ["--space", "road", "--budget", "4", "--jobs", "1", "--variant", "dd-adaptive"]
        if "--space" in args:
            base = base[2:]
        run = subprocess.run([advroad, "falsify"] + base + args + ["--out", out], capture_output=True, text=True)
        text = (run.stdout + run.stderr).strip()
        if run.returncode != 2 or len(text.splitlines()) != 1 or "error" not in text:
            problems.append(f"{name}: expected one error line and exit 2, got exit {run.returncode}: {text!r}")
        if os.path.exists(out):
            problems.append(f"{name}: bad input left {out} behind")


def main():
    advroad, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    problems = []
    bad_input(advroad, work, problems)
    falsify(advroad, os.path.join(work, "road"), "road", 20, 2, problems)
    falsify(advroad, os.path.join(work, "reactive"), "reactive", 8, 1, problems)
    falsify(advroad, os.path.join(work, "leader"), "leader", 6, 1, problems, ["--braking-window", "6"])
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
