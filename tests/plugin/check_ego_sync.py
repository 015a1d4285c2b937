#!/usr/bin/env python3
"""check_ego_sync.py NET.net.xml LOG.csv FCD.xml --length L --tolerance TOL [--ego ID] [--lanes A,B,...]
Asserts that SUMO had the ego where the plant was, by SUMO's own lane and lane
position (fcd.xml's lane and pos; its x, y are the pose the plugin sent and say
nothing of where SUMO thinks the ego is): at every step of log.csv, the point at
pos along that lane's shape in NET lies within TOL metres of the plant's front
bumper (log.csv's centre x, y moved L/2 along yaw) along the lane's direction there
(the plant's offset across the lane is printed, not checked). log.csv's t = 0 is the
first time fcd.xml has the ego (the plant starts from SUMO's pose there). With
--lanes: the lanes SUMO put the ego on (log.csv's lane_id, repeats removed) contain
A, B, ... one after the other with no other lane between them. Prints the largest
gaps and where; exits 1 on a failure."""
import argparse
import csv
import math
import sys
import xml.etree.ElementTree as ET


def lane_shapes(net):
    shapes = {}
    for lane in ET.parse(net).getroot().iter("lane"):
        points = [tuple(map(float, p.split(",")[:2])) for p in lane.get("shape").split()]
        shapes[lane.get("id")] = (points, float(lane.get("length")))
    return shapes


def point_along(points, length, pos):
    """The point at lane position pos (SUMO's lane length) along the shape, and the unit direction there."""
    shape_len = sum(math.dist(a, b) for a, b in zip(points, points[1:]))
    left = min(max(pos, 0.0), length) * (shape_len / length if length > 0 else 1.0)
    for a, b in zip(points, points[1:]):
        l = math.dist(a, b)
        if l > 0 and (left <= l or b == points[-1]):
            f = left / l
            return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])), ((b[0] - a[0]) / l, (b[1] - a[1]) / l)
        left -= l
    return points[-1], (1.0, 0.0)


def sumo_places(fcd, ego):
    out = {}
    for step in ET.parse(fcd).getroot().iter("timestep"):
        for v in step.iter("vehicle"):
            if v.get("id") == ego:
                out[round(float(step.get("time")), 3)] = (v.get("lane"), float(v.get("pos")))
    return out


def lane_runs(lanes):
    runs = []
    for lane in lanes:
        if lane and (not runs or runs[-1] != lane):
            runs.append(lane)
    return runs


def main(argv):
    p = argparse.ArgumentParser()
    p.add_argument("net")
    p.add_argument("log")
    p.add_argument("fcd")
    p.add_argument("--length", type=float, required=True)
    p.add_argument("--tolerance", type=float, required=True)
    p.add_argument("--ego", default="ego")
    p.add_argument("--lanes", default="")
    a = p.parse_args(argv[1:])
    shapes = lane_shapes(a.net)
    places = sumo_places(a.fcd, a.ego)
    start = min(places) if places else 0.0
    worst_along, worst_across, compared, lanes = (0.0, None, ""), (0.0, None, ""), 0, []
    with open(a.log) as f:
        for row in csv.DictReader(f):
            t = round(float(row["t"]) + start, 3)
            lanes.append(row["lane_id"])
            if t not in places:
                continue
            yaw = float(row["yaw"])
            front = (float(row["x"]) + 0.5 * a.length * math.cos(yaw), float(row["y"]) + 0.5 * a.length * math.sin(yaw))
            lane, pos = places[t]
            (sx, sy), (ux, uy) = point_along(*shapes[lane], pos)
            along = (front[0] - sx) * ux + (front[1] - sy) * uy
            across = -(front[0] - sx) * uy + (front[1] - sy) * ux
            compared += 1
            if abs(along) > abs(worst_along[0]):
                worst_along = (along, t, lane)
            if abs(across) > abs(worst_across[0]):
                worst_across = (across, t, lane)
    if compared == 0:
        print(f"FAIL no step of {a.log} has the ego in {a.fcd}")
        return 1
    ok = abs(worst_along[0]) <= a.tolerance
    failed = not ok
    print(f"{'ok  ' if ok else 'FAIL'} SUMO's front within {a.tolerance} m of the plant's along its lane at {compared} steps: "
          f"largest {worst_along[0]:+.3f} m (plant ahead > 0) at t = {worst_along[1]} s on lane {worst_along[2]}")
    print(f"     the plant's front off SUMO's lane position across the lane: largest {worst_across[0]:+.3f} m "
          f"at t = {worst_across[1]} s on lane {worst_across[2]}")
    if a.lanes:
        want = a.lanes.split(",")
        runs = lane_runs(lanes)
        found = any(runs[i:i + len(want)] == want for i in range(len(runs)))
        failed += not found
        near = runs
        if want[0] in runs:
            i = runs.index(want[0])
            near = runs[max(0, i - 1):i + len(want) + 1]
        print(f"{'ok  ' if found else 'FAIL'} lanes {' '.join(want)} in a row in lane_id (there: {' '.join(near)})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
