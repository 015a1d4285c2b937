"""The blocks of docs/networks.md: the worked example on SUMO's grid6 network (the
scenario files and transcripts), the Bologna table and the OSM circuit table."""

import csv
import math
import os
import re

import speed_profile
from docblock import ROOT, InputError, read_json, read_text

from .cases import ACOSTA_SCALE, INPUTS, PRODUCT
from .reading import num, provenance


# --- networks ------------------------------------------------------------------------

def transcript(run):
    """The command and what it printed, as a shell session shows them."""
    shown = " ".join(run.info["command"])
    text = run.data.rstrip("\n")
    code = run.info.get("exit_code")
    return ["```text", f"$ {shown}", text, *(["$ echo $?", str(code)] if code else []), "```", ""]


def scenario_file(run, file=None):
    (file,) = [file] if file else INPUTS[run.name]
    return [f"`{file}`:", "", "```yaml", read_text(os.path.join(run.folder, file)).rstrip("\n"), "```", ""]


def networks_block(runs):
    lines = provenance(runs, "the commands below, run in a folder holding the scenario file shown "
                       "(advroad run's progress lines left out)")
    lines += scenario_file(runs[0])
    for r in runs:
        lines += transcript(r)
    return lines


def run_outputs(run):
    """The output folder a run printed ('outputs in DIR: ...')."""
    for line in run.data.splitlines():
        if line.strip().startswith("outputs in "):
            return os.path.join(run.folder, line.strip()[len("outputs in "):].split(":")[0].replace(".../", "", 1))
    raise InputError(f"{os.path.join(run.folder, PRODUCT[run.name])}: no 'outputs in' line")


def log_rows(folder):
    path = os.path.join(folder, "log.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except FileNotFoundError:
        raise InputError(f"{path}: file not found")
    if not rows or any(k not in rows[0] for k in ("t", "s", "v", "fallback")):
        raise InputError(f"{path}: no rows with columns t, s, v, fallback")
    return rows


def longest_stop(rows, v_stop=0.1):
    """(t from, t to, s) of the longest stretch of steps below v_stop once the car has moved, or None."""
    best, start = None, None
    moved = next((i for i, row in enumerate(rows) if float(row["v"]) >= v_stop), len(rows))
    for i, row in enumerate(rows + [None]):
        if i < moved:
            continue
        if row is not None and float(row["v"]) < v_stop:
            start = i if start is None else start
            continue
        if start is not None:
            first, last = rows[start], rows[i - 1]
            if best is None or float(last["t"]) - float(first["t"]) > best[1] - best[0]:
                best = (float(first["t"]), float(last["t"]), float(first["s"]))
            start = None
    return best


def traffic_row(run):
    folder = run_outputs(run)
    m = read_json(os.path.join(folder, "metrics.json"))
    rows = log_rows(folder)
    stop = longest_stop(rows)
    fallback_v = [float(r["v"]) for r in rows if r["fallback"] != "none"]
    key = lambda k: m.get(k, "n/a")
    return (f"| {m.get('terminal', run.folder.rsplit(os.sep, 1)[-1])} | {key('red_light_entries')} | "
            f"{key('fallback_steps')} | {key('failsafe_steps')} | {key('collisions')} | "
            + (f"t = {stop[0]:.1f} to {stop[1]:.1f} s at s = {stop[2]:.0f} m" if stop else "none") + " | "
            + (f"{len(fallback_v)}, below {max(fallback_v):.1f} m/s" if fallback_v else "0") + " |")


def networks_traffic_block(runs):
    lines = networks_block(runs)
    lines += ["From each run's `metrics.json` and `log.csv` (a stop: the longest stretch below 0.1 m/s after "
              "the start):", "",
              "| run | red-light entries | fallback steps | fail-safe steps | collisions | longest stop | "
              "steps with a fallback, their speed |", "|---|---|---|---|---|---|---|"]
    return lines + [traffic_row(r) for r in runs]


def fail_safe_times(rows):
    times = [f"{float(r['t']):.2f}" for r in rows if r["fallback"] == "failsafe"]
    return f"; fail-safe steps at t = {', '.join(times)} s" if times else "; no fail-safe step"


def bologna_block(runs):
    """advroad run on Bologna with all and a quarter of its traffic, each beside the same
    SUMO run with SUMO's own driver for the ego (--ego-driver sumo: SUMO's cost alone; its
    metrics.json has no steps, so only its CPU time is shown)."""
    lines = provenance(runs, "`advroad run` on Bologna's `acosta` scenario (the scenario file below; "
                       "`acosta-scale.yaml` is the same with `sumo.args` " + ACOSTA_SCALE.split(":", 1)[1].strip() +
                       ", SUMO's traffic thinned to a quarter), each also with `--ego-driver sumo`: the same SUMO run "
                       "with SUMO's own driver for the ego to the same end, no controller: SUMO alone")
    lines += scenario_file(runs[0], "acosta.yaml")
    lines += ["| traffic | background vehicles | outcome | sim time [s] | CPU [s] | real time, CPU | real time, wall | "
              "SUMO alone: CPU [s] | fail-safe steps | fallback steps |", "|" + "---|" * 10]
    by_case = {os.path.basename(r.folder): r for r in runs}
    for traffic, shown in (("all", "all"), ("scale", "scale 0.25")):
        r, alone = by_case[traffic], by_case[f"{traffic}-sumo"]
        m = read_json(os.path.join(run_outputs(r), "metrics.json"))
        sim, cpu, cpu_alone = m.get("sim_time_s"), r.info.get("cpu_time_s"), alone.info.get("cpu_time_s")
        ratio = lambda t, c: f"{t / c:.1f}x" if t and c else "n/a"
        lines.append(f"| {shown} | {m.get('background_vehicles', 'n/a')} | {m.get('outcome', 'n/a')} | {num(sim, '{:.1f}')} | "
                     f"{num(cpu, '{:.1f}')} | {ratio(sim, cpu)} | {num(m.get('real_time_factor'), '{:.2f}x')} | "
                     f"{num(cpu_alone, '{:.1f}')} | "
                     f"{m.get('failsafe_steps', 'n/a')} | {m.get('fallback_steps', 'n/a')} |")
    lines += ["", "Where the fallback steps fall (`log.csv`; a stop: the longest stretch below 0.1 m/s once the car "
              "has moved):", ""]
    for traffic in ("all", "scale"):
        rows = log_rows(run_outputs(by_case[traffic]))
        steps = [r for r in rows if r["fallback"] != "none"]
        stop = longest_stop(rows)
        slow = sum(float(r["v"]) < 3 for r in steps)
        lines.append(f"- {traffic}: {len(steps)} steps, {slow} of them below 3 m/s" +
                     (f", from t = {float(steps[0]['t']):.1f} to {float(steps[-1]['t']):.1f} s" if steps else "") +
                     (f"; the longest stop t = {stop[0]:.1f} to {stop[1]:.1f} s at s = {stop[2]:.0f} m" if stop else "") +
                     fail_safe_times(rows))
    return lines


# --- networks-osm-circuit ------------------------------------------------------------

def config_number(file, key):
    """A number `key: value` of a config file of the source tree (config/*.yaml)."""
    path = os.path.join(ROOT, file)
    match = re.search(rf"^\s*{key}:\s*([0-9.eE+-]+)", read_text(path), re.MULTILINE)
    if not match:
        raise InputError(f"{path}: no key {key}")
    return float(match.group(1))


def osm_circuit_block(runs):
    """Each run against the fastest speed profile of the road it drove at the car's a_max
    and at the planning margin's (tools/speed_profile.py), and where the link road's run
    stopped."""
    a_max = config_number("config/vehicle.yaml", "a_comb_max")
    planning = a_max * config_number("config/mpc.yaml", "planning_accel_fraction")
    steer = math.tan(config_number("config/vehicle.yaml", "delta_max")) / config_number("config/vehicle.yaml", "wheelbase")
    lines = provenance(runs, "`advroad run` on SUMO's spreewaldring circuit (the scenario files below), each run's "
                       "mean speed against the fastest speed profile of the road it drove (`tools/speed_profile.py` "
                       "on its `log.csv`)")
    lines += scenario_file(runs[0], "spreewald.yaml") + scenario_file(runs[0], "spreewald-link.yaml")
    lines += [f"| route | terminal | outcome | distance [m] | mean speed [m/s] | profile at a_max {a_max:g} [m/s] | "
              f"run / profile | profile at {planning:g} (the planning margin) [m/s] | run / profile | "
              "kappa [1/m] | fallback / fail-safe steps | departures |", "|" + "---|" * 12]
    stops = []
    for r in runs:
        folder = run_outputs(r)
        m = read_json(os.path.join(folder, "metrics.json"))
        try:
            full, margin = (speed_profile.compare(os.path.join(folder, "log.csv"), a) for a in (a_max, planning))
        except speed_profile.InputError as e:
            raise InputError(str(e))
        link = os.path.basename(r.folder) == "hairpin"
        # A run that stands still until its time limit has no mean speed to compare.
        speeds = (["-"] * 4 if link else [f"{full['profile_mean_speed_mps']:.2f}", f"{full['ratio']:.3f}",
                                          f"{margin['profile_mean_speed_mps']:.2f}", f"{margin['ratio']:.3f}"])
        lines.append(f"| {'link road' if link else 'main loop'} | {m.get('terminal', 'n/a')} | {m.get('outcome', 'n/a')} | "
                     f"{full['distance_m']:.0f} | {full['run_mean_speed_mps']:.2f} | {' | '.join(speeds)} | "
                     f"{full['kappa_min']:.3f} to {full['kappa_max']:.3f} | {m.get('fallback_steps', 'n/a')} / "
                     f"{m.get('failsafe_steps', 'n/a')} | {m.get('road_departures', 'n/a')} |")
        stop = longest_stop(log_rows(folder))
        if link and stop:
            stops.append(f"The link road's run stands from t = {stop[0]:.1f} s to its end at s = {stop[2]:.0f} m, "
                         f"where the reference's curvature reaches {max(abs(full['kappa_min']), full['kappa_max']):.3f} "
                         f"1/m; the car steers at most tan(delta_max) / L = {steer:.3f} 1/m.")
    return lines + [""] + stops
