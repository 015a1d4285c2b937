#!/usr/bin/env python3
"""check_share_table.py OUT SCENARIO SHARES: the folder of `advroad compare --shares SHARES`
on SCENARIO (its name) holds the study's table with a row per share, in the order given,
with the expected columns; share 0 has no controlled vehicle (the ego included: its
log.csv has no rows, fleet.csv none); a share > 0 has fleet vehicles and none of them
collided or left its lane; the plots are there."""
import csv
import json
import sys
from pathlib import Path

COLUMNS = ["scenario", "share", "controlled_vehicles", "network_trips", "network_mean_travel_time_s",
           "network_mean_time_loss_s", "network_mean_speed_mps", "network_halts", "network_fleet_mean_time_loss_s",
           "network_others_mean_time_loss_s", "fleet_vehicles", "fleet_collisions", "fleet_road_departures",
           "fleet_red_light_entries", "fleet_min_gap_m", "fleet_min_edge_margin_m", "fleet_fallback_steps",
           "fleet_solve_time_mean_s", "outcome"]
NETWORK = ["network_trips", "network_mean_travel_time_s", "network_mean_time_loss_s", "network_mean_speed_mps",
           "network_halts"]


def rows_of(path):
    with path.open() as f:
        return list(csv.reader(f))


def main():
    out, scenario, shares = Path(sys.argv[1]), sys.argv[2], sys.argv[3].split(",")
    problems = []
    table = rows_of(out / "table.csv")
    if table[0] != COLUMNS:
        problems.append(f"table.csv columns {table[0]}, expected {COLUMNS}")
    rows = [dict(zip(table[0], r)) for r in table[1:]]
    if [r["share"] for r in rows] != shares or any(r["scenario"] != scenario for r in rows):
        problems.append(f"table.csv rows {[(r['scenario'], r['share']) for r in rows]}, expected a row per share {shares}")
    for r in rows:
        share = float(r["share"])
        run = out / scenario / f"share-{r['share']}"
        for key in NETWORK:
            if r[key] == "":
                problems.append(f"share {r['share']}: no {key}")
        if not (run / "fleet_trips.png").is_file():
            problems.append(f"{run}: no fleet_trips.png")
        metrics = json.loads((run / "metrics.json").read_text())
        if metrics.get("controlled_vehicles") != int(r["controlled_vehicles"]):
            problems.append(f"share {r['share']}: the table's controlled_vehicles is not metrics.json's")
        if share == 0:
            if r["controlled_vehicles"] != "0" or r["fleet_vehicles"] != "0":
                problems.append(f"share 0: {r['controlled_vehicles']} controlled vehicles, {r['fleet_vehicles']} in the fleet")
            for name in ("log.csv", "fleet.csv"):
                if len(rows_of(run / name)) != 1:
                    problems.append(f"share 0: {name} has rows (a controlled vehicle)")
        else:
            if int(r["fleet_vehicles"]) < 1 or int(r["controlled_vehicles"]) != int(r["fleet_vehicles"]) + 1:
                problems.append(f"share {r['share']}: {r['fleet_vehicles']} fleet vehicles, {r['controlled_vehicles']} controlled")
            for key in ("fleet_collisions", "fleet_road_departures"):
                if r[key] != "0":
                    problems.append(f"share {r['share']}: {key} {r[key]}")
    md = (out / "table.md").read_text().splitlines()
    md_rows = [line for line in md if line.startswith(f"| {scenario} |")]
    if len(md_rows) != len(shares):
        problems.append(f"table.md has {len(md_rows)} rows of {scenario}, expected {len(shares)}")
    if not (out / f"{scenario}_shares.png").is_file():
        problems.append(f"no {scenario}_shares.png")
    for p in problems:
        print("FAIL:", p)
    if problems:
        return 1
    print(f"ok: {len(rows)} rows, shares {shares}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
