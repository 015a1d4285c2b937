#!/usr/bin/env python3
"""check_table.py OUT_DIR ROAD VARIANT... : what advroad compare wrote into OUT_DIR for
one road and these variants: table.md and table.csv with the paper's layout (a row per
metric, a column per variant, the paper's figure beside ours where it has one), the
overlay plots, and each run's folder."""
import csv
import os
import sys

MD_ROWS = ["mean solve time [s]", "mean combined acceleration [m/s^2]", "completed", "distance [m]", "road departures",
           "min edge margin [m]", "max abs(d) [m]", "v max [m/s]", "fallback steps", "relaxed terminal steps",
           "max kmax_ahead - kmax_used [1/m]", "candidate-infeasible steps", "solver failures"]
CSV_ROWS = ["horizon_s", "solve_time_mean_s", "solve_time_mean_s_paper", "comb_acc_mean", "comb_acc_mean_paper", "completed",
            "outcome", "distance_m", "road_departures", "min_edge_margin_m", "max_abs_d_m", "v_max_mps", "fallback_steps",
            "terminal_relaxed_steps", "max_kmax_gap", "candidate_infeasible_steps", "solver_failure_steps"]
# The paper's dd-adaptive at 2 s (SPEC section 7).
PAPER = {("city", "dd-adaptive@2"): "(paper 0.0368)", ("country", "dd-adaptive@2"): "(paper 0.0428)"}

failures = []


def expect(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def main(out, road, variants):
    md = open(os.path.join(out, "table.md")).read().splitlines()
    header = "| road | metric | " + " | ".join(variants) + " |"
    expect(header in md, "table.md header " + header)
    rows = [l for l in md if l.startswith("| " + road + " ")]
    cells = [[c.strip() for c in l.strip("|").split("|")] for l in rows]
    expect([c[1] for c in cells] == MD_ROWS, "table.md rows of %s: %s" % (road, [c[1] for c in cells]))
    expect(all(len(c) == 2 + len(variants) for c in cells), "table.md: a cell per variant in every row")
    for i, v in enumerate(variants):
        completed = cells[2][2 + i] if len(cells) > 2 and len(cells[2]) > 2 + i else ""
        expect(completed == "yes" or completed.startswith("no ("), "%s completed: %r" % (v, completed))
        if (road, v) in PAPER:
            expect(PAPER[(road, v)] in cells[0][2 + i], "%s mean solve time beside the paper's: %r" % (v, cells[0][2 + i]))

    with open(os.path.join(out, "table.csv")) as f:
        table = list(csv.reader(f))
    expect(table[0] == ["road", "long_horizon_s", "metric"] + variants, "table.csv header %s" % table[0])
    keys = [r[2] for r in table[1:] if r[0] == road]
    expect(keys == CSV_ROWS, "table.csv rows of %s: %s" % (road, keys))
    expect(all(len(r) == 3 + len(variants) for r in table), "table.csv: a field per variant in every row")

    for suffix in ("speed", "lateral"):
        png = os.path.join(out, "%s_%s.png" % (road, suffix))
        expect(os.path.getsize(png) > 10000 if os.path.exists(png) else False, "overlay plot " + png)
    for v in variants:
        terminal, _, horizon = v.partition("@")
        run = os.path.join(out, road, "%s-%ss" % (terminal, horizon))
        for name in ("metrics.json", "log.csv", "run.log", "speed.png"):
            expect(os.path.exists(os.path.join(run, name)), "run folder file " + os.path.join(run, name))
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3:]))
