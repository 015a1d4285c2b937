"""The blocks of the controller's own runs: the fleet's cost (docs/fleet.md), the leader
stress run (docs/design/guarantee.md), the falsifier's table (docs/falsify.md) and the
README's excerpt of it."""

import csv
import os

from docblock import InputError

from .cases import TOOL
from .reading import num, provenance, span


# --- fleet ---------------------------------------------------------------------------

def fleet_block(runs):
    (run,) = runs
    lines = provenance(runs, "`tools/bench_fleet` (vehicles standing along the city road at t = 0, "
                       f"{run.field('terminal')} at {run.field('horizon_s'):g} s, {run.field('sim_s'):g} simulated s "
                       "per run; the real-time factor is simulated seconds per wall-clock second)")
    lines += ["| controlled vehicles | threads | real-time factor | mean solve [ms] | wall s per simulated s and vehicle |",
              "|---|---|---|---|---|"]
    for row in run.field("rows"):
        if "failed" in row:
            lines.append(f"| {row['controlled_vehicles']} | {row['threads']} | failed | | |")
            continue
        rtf, n = row["real_time_factor"], row["controlled_vehicles"]
        lines.append(f"| {n} | {row['threads']} | {rtf:.2f} | {1e3 * row['solve_time_mean_s']:.2f} | "
                     f"{1 / (rtf * n):.3f} |")
    return lines


# --- leader-stress -------------------------------------------------------------------

STRESS_COLUMNS = [("variant", "variant", str), ("roads", "roads", int), ("completed", "completed", int),
                  ("roads_with_departures", "roads with departures", int), ("collisions", "collisions", int),
                  ("min_gap_m", "min gap [m]", "{:.3f}"), ("fallback_steps", "fallback steps", int),
                  ("failsafe_steps", "fail-safe steps", int),
                  ("candidate_infeasible_steps", "candidate-infeasible steps", int),
                  ("solver_failure_steps", "solver failures", int), ("min_edge_margin_m", "min edge margin [m]", "{:.3f}"),
                  ("solve_time_mean_s", "mean solve [ms]", "ms")]


def stress_rows(run):
    path = os.path.join(run.folder, "stress.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except FileNotFoundError:
        raise InputError(f"{path}: file not found")
    out = []
    for row in rows:
        cells = []
        for key, _, fmt in STRESS_COLUMNS:
            if key not in row:
                raise InputError(f"{path}: no column {key} (a run without --leader?)")
            v = row[key]
            if fmt is int or fmt is str:
                cells.append(v)
            elif v == "":
                cells.append("-")
            elif fmt == "ms":
                cells.append(f"{1e3 * float(v):.1f}")
            else:
                cells.append(fmt.format(float(v)))
        out.append("| " + " | ".join(cells) + " |")
    return out


def leader_stress_block(runs):
    (run,) = runs
    roads = run.field("roads")
    lines = provenance(runs, f"`advroad stress --leader` ({roads} random roads of {run.field('length_m'):g} m, "
                       f"a {run.field('run_up_m'):g} m run-up, lane half-width {run.field('half_width'):g} m, "
                       f"kmax {run.field('kappa_max'):g} 1/m, horizon {run.field('horizon_s'):g} s, seed "
                       f"{run.field('seed')}; a leader braking at up to b_L = "
                       f"{run.field('leader', 'worst_decel_mps2'):g} m/s^2, standstill gap g_0 = "
                       f"{run.field('leader', 'standstill_gap_m'):g} m)")
    lines += ["| " + " | ".join(h for _, h, _ in STRESS_COLUMNS) + " |", "|" + "---|" * len(STRESS_COLUMNS)]
    lines += stress_rows(run)
    cpu = run.info.get("cpu_time_s")
    lines += [""]
    if cpu and roads:
        lines.append(f"CPU per road: {cpu / roads:.1f} s, so 2,000 roads would take about "
                     f"{2000 * cpu / roads / 3600:.1f} h of CPU.")
    if run.field("errors"):
        lines.append("Errors: " + "; ".join(run.field("errors")))
    return lines


# --- falsify -------------------------------------------------------------------------

def valid_runs(run):
    return [e for e in run.field("runs") if e.get("valid") and "outcome" in e]


def falsify_row(run):
    w = run.field("worst")
    o = w.get("outcome", {})
    valid = valid_runs(run)
    total = lambda key: sum(e["outcome"][key] for e in valid)
    gap = min((e["outcome"]["min_gap_m"] for e in valid), default=None) if run.field("space") == "leader" else None
    return (f"| {run.field('space')} | {run.field('variant')} | {run.field('horizon_s'):g} | {run.field('dimension')} | "
            f"{run.field('evaluations')} | "
            f"{run.field('departures')} | {run.field('collisions')} | {run.field('start_infeasible')} | "
            f"{num(w.get('objective'))} | {o.get('end', 'n/a')}, {'exact' if w.get('replay_exact') else 'NOT exact'} | "
            f"{o.get('fallback_steps')} / {o.get('failsafe_steps')} / {o.get('terminal_relaxed_steps')} / "
            f"{o.get('candidate_infeasible_steps')} | {total('fallback_steps')} / {total('failsafe_steps')} / "
            f"{total('terminal_relaxed_steps')} / {total('candidate_infeasible_steps')} | {num(gap)} |")


def falsify_block(runs):
    lines = provenance(runs, "`advroad falsify`, one run per row")
    lines += ["| space | variant | horizon [s] | dimensions | evaluations | departures | collisions | infeasible starts | "
              "worst objective [m] | worst: end, replay | worst: fallback / fail-safe / relaxed / candidate-infeasible "
              "steps | all valid evaluations: fallback / fail-safe / relaxed / candidate-infeasible steps | "
              "min gap over valid evaluations [m] |", "|" + "---|" * 13]
    lines += [falsify_row(r) for r in runs]
    lines.append("")
    # What the rows imply, each sentence computed from the same files.
    timed = [r for r in runs if r.info.get("wall_time_s") and r.info.get("cpu_time_s")]
    if timed:
        per_wall = [round(r.field("evaluations") / r.info["wall_time_s"], 2) for r in timed]
        cpu_each = [round(r.info["cpu_time_s"] / r.field("evaluations"), 2) for r in timed]
        lines.append(f"Evaluations per second of wall time: {span(per_wall)}; CPU per evaluation: {span(cpu_each, ' s')} "
                     "(the load at each run's start is in the first table). An infeasible start ends after its "
                     "first step.")
    short = [r for r in runs if r.field("budget") / r.field("restarts") < r.field("dimension") + 1]
    if short:
        lines.append(f"In {len(short)} of these {len(runs)} runs a restart's budget is below CRS2's initial population "
                     "of n + 1 points (n the dimensions), so those runs amount to random sampling plus a short Sbplx "
                     "polish.")
    return lines


def broke(run):
    """What the search found for the worst case and over all valid evaluations, in words."""
    o, valid = run.field("worst").get("outcome", {}), valid_runs(run)
    found = []
    if run.field("departures"):
        found.append(f"{run.field('departures')} departures")
    if run.field("collisions"):
        found.append(f"{run.field('collisions')} collisions")
    for key, what in [("terminal_relaxed_steps", "relaxed"), ("fallback_steps", "fell back"),
                      ("failsafe_steps", "fail-safe")]:
        n = sum(e["outcome"][key] > 0 for e in valid)
        if n:
            found.append(f"{what} in {n}")
    return "; ".join(found) or "nothing", o.get("end", "n/a")


def falsify_summary_block(runs):
    """The README's excerpt: per variant and horizon, the worst margin after the budget and what broke."""
    sources = ", ".join(f"`{s}`" for s in sorted({r.source for r in runs}))
    lines = [f"Generated by `{TOOL}` from the runs of [falsify.md](docs/falsify.md#what-it-found) (their commands, "
             f"source trees ({sources}) and the machine's load are there); do not edit.", "",
             "| variant | horizon [s] | space | evaluations | worst margin to the edge or leader [m] | worst case's end | departures, "
             "collisions; valid evaluations that relaxed, fell back, went fail-safe |", "|---|---|---|---|---|---|---|"]
    spaces = ["road", "reactive", "leader"]
    order = ["dd-envelope", "dd-adaptive", "nndk-adaptive", "dd-fixed", "zero-velocity", "none"]
    for r in sorted(runs, key=lambda r: (r.field("horizon_s"), order.index(r.field("variant")),
                                         spaces.index(r.field("space")))):
        what, end = broke(r)
        lines.append(f"| {r.field('variant')} | {r.field('horizon_s'):g} | {r.field('space')} | "
                     f"{r.field('evaluations')} | {num(r.field('worst').get('objective'))} | {end} | {what} |")
    return lines
