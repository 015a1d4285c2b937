#!/usr/bin/env python3
"""The docs' generators and links, as a user and the demo use them.

    check_docs.py results|figures|links SOURCE_DIR WORK_DIR

- results: tools/results on a small folder shaped like tools/demo's output rewrites the
  README's block (and nothing around it), writes results.md and the speed plot, gives
  the same text twice; a README without the markers or a folder without table.csv:
  exit 2, one error line, nothing written.
- figures: tools/figures write, for each NAME, from a small folder shaped like the
  runs' outputs (for nndk-model, a small metrics file in the committed file's format; for
  nn-certify, a certify.json of 2 kmax at 2 a_max fractions), rewrites the block of a copy of NAME's real page (so its markers
  must be there) and nothing around it, twice the same; a missing input file or
  markers: exit 2, one line naming it, the page unchanged. A block read from a committed
  file (nndk-model): `tools/figures run` without a build gives the page's block as it is.
- links: every relative link and image of README.md and docs/ names a file that
  exists, and every #anchor a heading of its page.
Exit 0 when all hold; 1 with the list of what did not.
"""

import csv
import importlib.machinery
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True


def run(argv):
    p = subprocess.run(argv, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def read(path):
    with open(path) as f:
        return f.read()


def outside(text, name):
    """The page without its block NAME (the text a generator must leave alone)."""
    begin, end = text.find(f"<!-- BEGIN {name}:"), text.find(f"<!-- END {name} -->")
    return text[:begin] + text[end:] if begin >= 0 and end > begin else None


def block(text, name):
    begin, end = text.find(f"<!-- BEGIN {name}:"), text.find(f"<!-- END {name} -->")
    return text[begin:end] if begin >= 0 and end > begin else ""


def expect_one_line_error(code, err, needle, what, problems):
    lines = err.strip().splitlines()
    if code != 2 or len(lines) != 1 or needle not in lines[0]:
        problems.append(f"{what}: expected exit 2 and one line naming '{needle}', got {code}: {err.strip()!r}")


# --- tools/results -------------------------------------------------------------------

def demo_fixture(demo):
    """Two runs of the city road, as advroad compare writes them."""
    variants = ["none@2", "dd-adaptive@2", "dd-envelope@2"]
    write(os.path.join(demo, "compare", "table.csv"),
          "road,long_horizon_s,metric," + ",".join(variants) + "\n"
          "city,9,horizon_s,2,2,2\ncity,9,solve_time_mean_s,0.0128,0.0025,0.0026\n")
    write(os.path.join(demo, "compare", "table.md"),
          "| road | metric | none@2 | dd-adaptive@2 |\n|---|---|---|---|\n"
          "| city (long horizon 9 s) | mean solve time [s] | 0.0128 | 0.0025 (paper 0.0368) |\n"
          "| city | completed | no (road_departure) | yes |\n"
          "| city | distance [m] | 153 | 777 |\n"
          "| city | fallback steps | 34 | 0 |\n")
    runs = {"none-2s": {"completed": False, "outcome": "road_departure", "distance_m": 153.25, "road_departures": 1,
                        "min_edge_margin_m": -0.038, "v_max_mps": 13.9, "fallback_steps": 34, "failsafe_steps": 2,
                        "solve_time_mean_s": 0.0128, "comb_acc_mean": 1.03, "iterations_mean": 9.5},
            "dd-adaptive-2s": {"completed": True, "outcome": "completed", "distance_m": 776.5, "road_departures": 0,
                               "min_edge_margin_m": 0.475, "v_max_mps": 13.8889, "fallback_steps": 0,
                               "failsafe_steps": 0, "terminal_relaxed_steps": 351, "solve_time_mean_s": 0.0025,
                               "comb_acc_mean": 0.7317, "iterations_mean": 3.426, "sim_time_s": 80.0},
            "dd-envelope-2s": {"completed": True, "outcome": "completed", "distance_m": 776.5, "road_departures": 0,
                               "min_edge_margin_m": 0.496, "v_max_mps": 13.8889, "fallback_steps": 0,
                               "failsafe_steps": 0, "terminal_relaxed_steps": 0, "solve_time_mean_s": 0.0026,
                               "comb_acc_mean": 0.72, "iterations_mean": 3.5, "sim_time_s": 81.0}}
    for folder, metrics in runs.items():
        write(os.path.join(demo, "compare", "city", folder, "metrics.json"), json.dumps(metrics))
        end = metrics["distance_m"]
        write(os.path.join(demo, "compare", "city", folder, "log.csv"),
              "t,s,v,a\n" + "".join(f"{0.05 * i},{end * i / 20:.3f},{10 + i % 3},{0.1 * (i % 2)}\n" for i in range(21)))


def check_results(source, work, problems):
    tool = os.path.join(source, "tools", "results")
    demo = os.path.join(work, "demo")
    demo_fixture(demo)
    readme = os.path.join(work, "README.md")
    shutil.copy(os.path.join(source, "README.md"), readme)
    original = read(readme)
    if outside(original, "results") is None:
        problems.append("README.md: no results markers")
        return
    out = os.path.join(work, "docs", "results.md")
    code, _, err = run([tool, demo, "--out", out, "--readme", readme])
    if code != 0:
        problems.append(f"tools/results: exit {code}: {err.strip()}")
        return
    text = read(readme)
    if outside(text, "results") != outside(original, "results"):
        problems.append("tools/results changed the README outside its block")
    b = block(text, "results")
    for needle in ['"distance_m": 776.5', "| city | completed | no (road_departure) | yes |", "(paper 0.0368)"]:
        if needle not in b:
            problems.append(f"the README's block lacks {needle!r}")
    if "| city | distance [m] |" in b:
        problems.append("the README's block has a row it leaves to results.md (distance)")
    if "| city | 2 | yes | 81.0 | 80.0 | +1.2 % | 0 / 0 / 0 | 0 / 0 / 351 | 2.6 | 2.00 / 2.00 | 12.0 / 12.0 |" not in read(out):
        problems.append("tools/results: results.md lacks dd-envelope beside dd-adaptive")
    if "| 0.475 |" not in read(out) or not os.path.isfile(os.path.join(work, "docs", "img", "city_speed.svg")):
        problems.append("tools/results: results.md or img/city_speed.svg not written from the fixture")
    code, _, _ = run([tool, demo, "--out", out, "--readme", readme])
    if code != 0 or read(readme) != text:
        problems.append("tools/results: a second run changed the README")

    bare = os.path.join(work, "bare.md")
    write(bare, "# no markers\n")
    fresh = os.path.join(work, "fresh", "results.md")
    code, _, err = run([tool, demo, "--out", fresh, "--readme", bare])
    expect_one_line_error(code, err, "no 'results' markers", "tools/results, README without markers", problems)
    if os.path.exists(fresh) or read(bare) != "# no markers\n":
        problems.append("tools/results wrote a file although the README had no markers")
    empty = os.path.join(work, "empty-demo")
    os.makedirs(empty, exist_ok=True)
    code, _, err = run([tool, empty, "--out", fresh, "--readme", "none"])
    expect_one_line_error(code, err, "table.csv: file not found", "tools/results, no table.csv", problems)


# --- tools/figures -------------------------------------------------------------------

def load_tool(path):
    loader = importlib.machinery.SourceFileLoader("figures", path)
    spec = importlib.util.spec_from_loader("figures", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def outcome(**counts):
    o = {"end": "completed", "completed": True, "start_feasible": True, "min_edge_margin_m": 0.3,
         "road_margin_m": 0.3, "road_departures": 0, "fallback_steps": 0, "failsafe_steps": 0,
         "terminal_relaxed_steps": 0, "candidate_infeasible_steps": 0, "solver_failure_steps": 0,
         "distance_m": 100.0, "sim_time_s": 10.0, "max_speed_mps": 12.0, "min_gap_m": 0.0, "collisions": 0}
    o.update(counts)
    return o


def product(name, case):
    """What the case's command writes: {file: text}."""
    if name == "fleet":
        rows = [{"controlled_vehicles": 1, "threads": 1, "real_time_factor": 8.125, "solve_time_mean_s": 0.005,
                 "fleet_vehicles": 0},
                {"controlled_vehicles": 5, "threads": 2, "real_time_factor": 1.5, "solve_time_mean_s": 0.0095,
                 "fleet_vehicles": 4}]
        return {"bench_fleet.json": json.dumps({"counts": [1, 5], "threads": [1, 2], "sim_s": 10.0,
                                                "terminal": "dd-envelope", "horizon_s": 2.0, "rows": rows})}
    if name == "leader-stress":
        runs = [{"road": 0, "variant": "dd-envelope", "min_gap_m": 3.25}, {"road": 1, "variant": "dd-envelope",
                                                                          "min_gap_m": 7.5}]
        summary = {"roads": 2, "seed": 2, "kappa_max": 0.05, "length_m": 120.0, "run_up_m": 10.0, "half_width": 1.5,
                   "speed_limit": 22.2, "horizon_s": 2.0, "variants": ["dd-envelope"], "runs": runs, "errors": [],
                   "leader": {"worst_decel_mps2": 9.0, "standstill_gap_m": 3.0, "brakings_max": 3}}
        header = ("variant,roads,completed,roads_with_departures,road_departures,fallback_steps,failsafe_steps,"
                  "min_edge_margin_m,mean_speed_mps,solve_time_mean_s,terminal_relaxed_steps,max_kmax_gap,"
                  "candidate_infeasible_steps,solver_failure_steps,start_infeasible,collisions,min_gap_m\n")
        return {"stress.json": json.dumps(summary),
                "stress.csv": header + "dd-envelope,2,2,0,0,7,0,0.4041,8.1,0.0798,0,0,11,5,0,0,3.25\n"}
    if name == "nndk-model":
        rates = lambda acc, fn, fp, points: {"points": points, "accuracy": acc, "false_negative": fn,
                                             "false_positive": fp}
        per_kernel = [dict(rates(0.99, 0.009, 0.001, 600), kmax=0.015), dict(rates(0.98, 0.015, 0.005, 400), kmax=0.0035)]
        config = {"network": {"activation": "ELU", "width": 16, "depth": 3},
                  "training": {"epochs": 2, "batch": 1500, "validation_fraction": 0.05, "seed": 3, "threads": 2,
                               "unsafe_weight": 12.0},
                  "data": {"test_grid": [21, 17, 27]}}
        metrics = {"model": "nndk_elu_3x16.json", "variant": "ELU 3x16", "parameters": 641, "cutoff": 0.25,
                   "validation": rates(0.9925, 0.006, 0.0015, 50), "test": dict(rates(0.986, 0.0114, 0.0026, 1000),
                                                                              per_kernel=per_kernel),
                   "training_seconds": 12.34, "evaluation_seconds": 5.67, "data_seconds": 0.89,
                   "points": {"train": 950, "validation": 50, "test": 1000},
                   "epochs": [{"loss": 0.0138, "validation_accuracy": 0.9863}, {"loss": 0.0069, "validation_accuracy": 0.9925}],
                   "config": config, "environment": {"libtorch": "1.13.0", "threads": 2}}
        return {"nndk_elu_3x16.metrics.json": json.dumps(metrics)}
    if name == "nn-certify":
        def result(kmax, fraction, fp, worst):
            boundary = {"lattice": [21, 17, 27], "samples": 400, "false_positive": 150, "false_positive_rate": 0.375,
                        "beyond_grid": 10 if fraction == 1 else 12, "beyond_grid_rate": 0.025 if fraction == 1 else 0.03,
                        "false_positive_by_cells_to_safe": [140, 10, 0, 0, 0], "worst": worst}
            return {"kmax": kmax, "accel_fraction": fraction, "cells": 9639, "safe_cells": 5000, "false_positive": fp,
                    "false_negative": 50, "false_positive_rate": fp / 9639, "false_negative_rate": 50 / 9639,
                    "boundary": boundary, "kernel_seconds": 2.04, "certify_seconds": 1.96 if fraction == 1 else 1.5}
        worst = lambda excess: {"d": 0.5, "mu": 0.1, "v": 10.0, "cells_to_safe": 2, "v_excess_mps": excess}
        results = [result(0.0112, 1.0, 10, worst(1.25)), result(0.0112, 0.9, 20, worst(None)),
                   result(0.0891, 1.0, 5, None), result(0.0891, 0.9, 8, worst(0.5))]
        summary = [{"accel_fraction": f, "cells": 19278, "false_positive_rate": 0.001, "false_negative_rate": 0.005,
                    "boundary_samples": 800, "boundary_false_positive": 300, "boundary_false_positive_rate": 0.375,
                    "boundary_beyond_grid": 20, "boundary_beyond_grid_rate": 0.025} for f in (1.0, 0.9)]
        return {"certify.json": json.dumps({"model": "models/nndk_elu_3x16.json", "grid": [21, 17, 27],
                                            "planning_accel_fraction": 0.9,
                                            "sampling": {"refine": 1, "bisection_steps": 12}, "results": results,
                                            "summary": summary, "seconds": 7.5})}
    if name == "startup":
        return {"startup.txt": "command                 wall [ms]   cpu [ms]  libraries\n"
                               "advroad --help                7.8        2.7          5\n"
                               "advroad kernel --help        12.2       64.3          7\n"}
    if name.startswith("networks-"):
        if name == "networks-lane-change":
            return {"transcript.txt": "advroad: error: grid6.yaml: edge 'left_in' is 53.4 m long, too short\n"}
        if name == "networks-bologna":
            sumo_alone = case.endswith("-sumo")
            metrics = {"background_vehicles": 501 if case.startswith("all") else 127, "outcome": "completed",
                       "sim_time_s": 200.0 if sumo_alone else 198.7, "real_time_factor": 0.74, "failsafe_steps": 1,
                       "fallback_steps": 2}
            return {"transcript.txt": f"acosta-bologna dd-envelope @ 2.0 s: completed\n"
                                      f"  outputs in .../out/{case}: log.csv, metrics.json, 5 plots\n",
                    f"out/{case}/metrics.json": json.dumps(metrics),
                    f"out/{case}/log.csv": "t,s,v,fallback\n0,0.0,5.0,failsafe\n1,1.0,0.05,plan-backup\n"
                                           "2,1.0,0.0,none\n3,9.0,8.0,none\n"}
        if name == "networks-osm-circuit":
            # A straight 20 m in 10 s from rest (the link road: then a stop before a bend); the profile
            # accelerates from rest at a_max: 20 m in sqrt(2 * 20 / a_max) s (5 s at 1.6 m/s^2).
            stops = case == "hairpin"
            rows = "".join(f"{i},{2.0 * i if i < 10 or not stops else 20.0},{10.0 if i and (i < 10 or not stops) else 0.0},"
                           f"{0.4 if stops and i >= 10 else 0.0},20.0,none\n" for i in range(12 if stops else 11))
            return {"transcript.txt": f"spreewald {case}: completed\n  outputs in .../out/{case}: log.csv\n",
                    f"out/{case}/metrics.json": json.dumps({"terminal": "dd-envelope" if case != "dd-adaptive" else case,
                                                            "outcome": "time_limit" if stops else "completed",
                                                            "fallback_steps": 2, "failsafe_steps": 0,
                                                            "road_departures": 0}),
                    f"out/{case}/log.csv": "t,s,v,kappa,speed_limit,fallback\n" + rows}
        out = "out/env" if case == "dd-envelope" else "out/grid6"
        files = {"transcript.txt": f"grid6 {case} @ 2.0 s: completed\n  666 m in 80.6 s\n"
                                   f"  outputs in .../{out}: log.csv, metrics.json, 5 plots\n"}
        if name == "networks-traffic":
            files[f"{out}/metrics.json"] = json.dumps({"terminal": case, "red_light_entries": 2, "fallback_steps": 3,
                                                       "failsafe_steps": 0, "collisions": 0})
            files[f"{out}/log.csv"] = ("t,s,v,fallback\n0,0.0,5.0,none\n1,1.0,0.05,plan-backup\n"
                                       "2,1.0,0.0,none\n3,1.0,0.0,none\n4,1.5,2.5,plan-backup\n")
        return files
    space, rest = case.split("-", 1)
    variant, horizon = rest.rsplit("-", 1)
    evaluations = [{"restart": 0, "index": 0, "objective": 0.123, "valid": True,
                    "outcome": outcome(fallback_steps=2, candidate_infeasible_steps=5, min_gap_m=4.5)},
                   {"restart": 1, "index": 0, "objective": 10.0, "valid": False,
                    "outcome": outcome(start_feasible=False, failsafe_steps=17, road_departures=1)}]
    worst = dict(evaluations[0], margin_m=0.123, replay_margin_m=0.123, replay_exact=True, case_file="worst_case.json")
    return {"falsify.json": json.dumps({"space": space, "variant": variant, "horizon_s": float(horizon.rstrip("s")),
                                        "budget": 40, "seed": 1,
                                        "jobs": 2, "restarts": 2, "dimension": 24, "evaluations": 2,
                                        "departures": 0, "collisions": 0, "start_infeasible": 1,
                                        "failed_evaluations": 0, "worst": worst, "runs": evaluations,
                                        "errors": [],
                                        # the build's own tree, which the tables name over run.json's
                                        **({"provenance": {"source": "def5678"}} if space == "leader" else {})})}


def figures_fixture(figures, runs):
    for name, cases in figures.CASES.items():
        for case, args in cases.items():
            folder = os.path.join(runs, name, case)
            command = [a.replace("{out}", f"out/figures/{name}/{case}") for a in args]
            write(os.path.join(folder, "run.json"),
                  json.dumps({"command": command, "source": "abc1234", "cores": 2, "load_average_start": [1, 2, 3],
                              "wall_time_s": 60.5, "cpu_time_s": 100.0, "exit_code": figures.finished(name)[0]}))
            for file, text in {**figures.INPUTS.get(name, {}), **product(name, case)}.items():
                write(os.path.join(folder, file), text)


EXPECTED = {"fleet": ["| 1 | 1 | 8.12 | 5.00 |", "| 5 | 2 | 1.50 | 9.50 | 0.133 |",
                      "tools/bench_fleet --counts 1,5,20,50 --sim-s 10"],
            "leader-stress": ["| dd-envelope | 2 | 2 | 0 | 0 | 3.250 | 7 | 0 | 11 | 5 | 0.404 | 79.8 |",
                              "CPU per road: 50.0 s",
                              "advroad stress --leader"],
            "falsify": ["| road | dd-envelope | 2 | 24 | 2 | 0 | 0 | 1 | 0.123 | completed, exact | 2 / 0 / 0 / 5 | "
                        "2 / 0 / 0 / 5 | n/a |", "| leader | dd-envelope | 2 | 24 |", "| reactive | dd-adaptive | 9 | 24 |",
                        "| 4.500 |",
                        "Evaluations per second of wall time: 0.03; CPU per evaluation: 50.0 s", "advroad falsify --space reactive", "| `abc1234` | 60.5 | 100.0 | 2 | 1.0 / 2.0 / 3.0 | 0 |",
                        "--out out/figures/falsify/leader-dd-envelope-2s` | `def5678` |"],
            "falsify-summary": ["| dd-envelope | 2 | road | 2 | 0.123 | completed | fell back in 1 |",
                                "| dd-adaptive | 9 | reactive | 2 | 0.123 | completed | fell back in 1 |",
                                "source trees (`abc1234`, `def5678`)", "(docs/falsify.md#what-it-found)"],
            "nndk-model": ["| test (kmax 0.015 and 0.0035, 21 x 17 x 27) | 1,000 | **98.600** | **1.140** | **0.260** | "
                           "99.33 / 0.61 / 0.05 |", "| test, kmax 0.0035 | 400 | 98.000 | 1.500 | 0.500 | |",
                           "| validation (5 % of the training points) | 50 | **99.250** | **0.600** | **0.150** | "
                           "99.19 / 0.70 / 0.11 |", "test acc -0.730, fn +0.530, fp +0.210; validation acc +0.060",
                           "0.0138 98.63 %, 0.0069 99.25 %.", "| 12.3 | 5.7 | 0.9 |",
                           "from `models/nndk_elu_3x16.metrics.json`", "Not re-trained",
                           "seed 3, unsafe_weight 12, cut-off 0.25, 2 epochs"],
            "nn-certify": ["| 2 kmax, 1 a_max | 19,278 | 0.100 | 0.500 | 800 | 37.5 % | 20 (2.50 %) |",
                           "| 2 kmax, 0.9 a_max (the planning margin) |",
                           "| 0.01120 | 0.104 / 0.207 | 0.519 / 0.519 | 400 / 400 | 37.5 / 37.5 | 10 / 12 (2.50 / 3.00 %) "
                           "| 2, 1.25 m/s / 2, n/a |", "| 0.08910 | 0.052 / 0.083 |", "| - / 2, 0.50 m/s |",
                           "1 a_max 280 / 20 / 0 / 0 / 0; 0.9 a_max 280 / 20 / 0 / 0 / 0.",
                           "largest speed excess: 1.25 m/s (kmax 0.01120, 1 a_max)",
                           "4 kernels and their comparisons in 8 s: 2.0 s per kernel", "1.5 to 2.0 s per comparison",
                           "`advroad nn-certify models/nndk_elu_3x16.json --out out/figures/nn-certify/certify`",
                           "grid 21 x 17 x 27, refine 1, 12 bisection steps, margin 0.9"],
            "startup": ["| `advroad --help` | 5 | 7.8 | 2.7 |", "| `advroad kernel --help` | 7 | 12.2 | 64.3 |",
                        "`advroad kernel --help`: 64.3 ms (NOT under the 50 ms", "started 20 times"],
            "networks-lane-change": ["$ advroad run grid6.yaml\nadvroad: error: grid6.yaml: edge 'left_in'",
                                     "$ echo $?\n2\n```", "  lane: 1\n", "| 2 |"],
            "networks-run": ["$ advroad run grid6.yaml\ngrid6 lane-0 @ 2.0 s", "  lane: 0\n", "name: grid6\n"],
            "networks-traffic": ["--terminal dd-envelope --out out/env\ngrid6 dd-envelope",
                                 "| dd-adaptive | 2 | 3 | 0 | 0 | t = 1.0 to 3.0 s at s = 1 m | 2, below 2.5 m/s |",
                                 "routes: /usr/share/sumo/tools/game/grid6/grid6.rou.xml"],
            "networks-compare": ["--variants dd-fixed@2,dd-adaptive@2,dd-envelope@2 --out out/grid6-compare"],
            "networks-osm-circuit": ["| main loop | dd-adaptive | completed | 20 | 2.00 | 4.00 | 0.500 | 3.79 | 0.527 | "
                                     "0.000 to 0.000 | 2 / 0 | 0 |", "| link road | dd-envelope | time_limit | 20 | 1.82 | "
                                     "- | - | - | - | 0.000 to 0.400 |", "stands from t = 10.0 s to its end at s = 20 m, "
                                     "where the reference's curvature reaches 0.400 1/m; the car steers at most "
                                     "tan(delta_max) / L = 0.255 1/m.", "  route: [\"172927073#2\""],
            "networks-bologna": ["| all | 501 | completed | 198.7 | 100.0 | 2.0x | 0.74x | 100.0 | 1 | 2 |",
                                 "| scale 0.25 | 127 |", "run acosta-scale.yaml --ego-driver sumo --out out/scale-sumo",
                                 "- all: 2 steps, 1 of them below 3 m/s, from t = 0.0 to 1.0 s; the longest stop "
                                 "t = 1.0 to 2.0 s at s = 1 m; fail-safe steps at t = 0.00 s", "  to: 134b\n"]}


def check_figures(source, work, problems):
    tool = os.path.join(source, "tools", "figures")
    figures = load_tool(tool)
    runs = os.path.join(work, "runs")
    figures_fixture(figures, runs)
    for name, page in figures.PAGES.items():
        copy = os.path.join(work, name + ".md")
        shutil.copy(os.path.join(source, page), copy)
        original = read(copy)
        if outside(original, f"figures:{name}") is None:
            problems.append(f"{page}: no figures:{name} markers")
            continue
        code, _, err = run([tool, "write", name, "--runs", runs, "--doc", copy])
        if code != 0:
            problems.append(f"tools/figures write {name}: exit {code}: {err.strip()}")
            continue
        text = read(copy)
        if outside(text, f"figures:{name}") != outside(original, f"figures:{name}"):
            problems.append(f"tools/figures write {name} changed {page} outside its block")
        for needle in EXPECTED[name]:
            if needle not in block(text, f"figures:{name}"):
                problems.append(f"tools/figures write {name}: the block lacks {needle!r}")
        code, _, _ = run([tool, "write", name, "--runs", runs, "--doc", copy])
        if code != 0 or read(copy) != text:
            problems.append(f"tools/figures write {name}: a second run changed the page")

    # A block read from a committed file: `run` needs no build, and the page's block is what
    # the committed file gives (a changed metrics file without its page rewritten fails here).
    for name, committed in figures.COMMITTED.items():
        copy = os.path.join(work, name + "-committed.md")
        page = os.path.join(source, figures.PAGES[name])
        shutil.copy(page, copy)
        code, _, err = run([tool, "run", name, "--runs", os.path.join(work, "committed"), "--doc", copy,
                            "--advroad", os.path.join(work, "no-advroad")])
        if code != 0:
            problems.append(f"tools/figures run {name} (reads {committed}): exit {code}: {err.strip()}")
        elif read(copy) != read(page):
            problems.append(f"{figures.PAGES[name]}: its figures:{name} block is not what {committed} gives "
                            f"(run `tools/figures run {name}`)")

    copy = os.path.join(work, "falsify.md")
    before = read(copy)
    case = next(iter(figures.CASES["falsify"]))
    missing = os.path.join(runs, "falsify", case, "falsify.json")
    os.remove(missing)
    code, _, err = run([tool, "write", "falsify", "--runs", runs, "--doc", copy])
    expect_one_line_error(code, err, f"{missing}: file not found", "tools/figures, a missing falsify.json", problems)
    if read(copy) != before:
        problems.append("tools/figures changed the page although an input file was missing")
    bare = os.path.join(work, "bare.md")
    write(bare, "# no markers\n")
    code, _, err = run([tool, "write", "fleet", "--runs", runs, "--doc", bare])
    expect_one_line_error(code, err, "no 'figures:fleet' markers", "tools/figures, a page without markers", problems)
    code, _, err = run([tool, "write", "weather", "--runs", runs])
    expect_one_line_error(code, err, "unknown figure 'weather'", "tools/figures, an unknown NAME", problems)


# --- links ---------------------------------------------------------------------------

def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_\[\]()]|\]\([^)]*\)", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path):
    text = re.sub(r"```.*?```", "", read(path), flags=re.S)
    return {slug(m) for m in re.findall(r"^#{1,6} +(.+?) *#*$", text, flags=re.M)}


def check_links(source, problems):
    pages = [os.path.join(source, "README.md")]
    for folder, _, files in os.walk(os.path.join(source, "docs")):
        pages += [os.path.join(folder, f) for f in files if f.endswith(".md")]
    for page in sorted(pages):
        text = re.sub(r"```.*?```", "", read(page), flags=re.S)
        text = re.sub(r"`[^`\n]*`", "", text)
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            if re.match(r"[a-z]+:", target):
                continue
            file, _, anchor = target.partition("#")
            full = os.path.normpath(os.path.join(os.path.dirname(page), file)) if file else page
            shown = f"{os.path.relpath(page, source)}: ({target})"
            if not os.path.exists(full):
                problems.append(f"{shown}: no file {os.path.relpath(full, source)}")
            elif anchor and full.endswith(".md") and anchor not in anchors(full):
                problems.append(f"{shown}: no heading #{anchor} in {os.path.relpath(full, source)}")


def main(argv):
    if len(argv) != 3 or argv[0] not in ("results", "figures", "links"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    what, source, work = argv
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    problems = []
    {"results": lambda: check_results(source, work, problems),
     "figures": lambda: check_figures(source, work, problems),
     "links": lambda: check_links(source, problems)}[what]()
    for p in problems:
        print(f"FAIL {p}")
    print(f"{what}: {'ok' if not problems else f'{len(problems)} problem(s)'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
