#!/usr/bin/env python3
"""check_lane_classes.py NET.net.xml LOG.csv VCLASS [--min-restricted-edges N]
Asserts that every lane the ego drove (log.csv's lane_id) allows vehicle class
VCLASS by the network's own permissions (a lane's allow / disallow, SUMO's
semantics: neither means all classes), and that the route passed at least N edges
with a lane VCLASS may not use (a bus lane beside the ego's lane, so the check
means something). Prints what it found; exits 1 on a failure."""
import csv
import sys
import xml.etree.ElementTree as ET


def allows(lane, vclass):
    allow, disallow = lane.get("allow"), lane.get("disallow")
    if allow is not None:
        classes = allow.split()
        return "all" in classes or vclass in classes
    if disallow is not None:
        classes = disallow.split()
        return "all" not in classes and vclass not in classes
    return True


def main(argv):
    net, log, vclass = argv[1], argv[2], argv[3]
    min_restricted = int(argv[argv.index("--min-restricted-edges") + 1]) if "--min-restricted-edges" in argv else 0
    lanes, edge_of = {}, {}
    for edge in ET.parse(net).getroot().iter("edge"):
        for lane in edge.iter("lane"):
            lanes[lane.get("id")] = lane
            edge_of[lane.get("id")] = edge
    with open(log) as f:
        driven = []
        for row in csv.DictReader(f):
            if row["lane_id"] and (not driven or driven[-1] != row["lane_id"]):
                driven.append(row["lane_id"])
    failed = 0
    restricted_edges = set()
    for lane_id in dict.fromkeys(driven):
        lane = lanes.get(lane_id)
        if lane is None:
            print(f"FAIL lane {lane_id} is not in {net}")
            failed += 1
            continue
        if not allows(lane, vclass):
            print(f"FAIL lane {lane_id} (allow={lane.get('allow')}, disallow={lane.get('disallow')}) does not allow {vclass}")
            failed += 1
        edge = edge_of[lane_id]
        others = [l.get("id") for l in edge.iter("lane") if not allows(l, vclass)]
        if others and edge.get("function") != "internal":
            restricted_edges.add(edge.get("id"))
            print(f"ok   edge {edge.get('id')}: drove {lane_id}, not {', '.join(others)} (not for {vclass})")
    print(f"{'ok  ' if not failed else 'FAIL'} {len(set(driven))} lanes driven, all allow {vclass}: {not failed}")
    if len(restricted_edges) < min_restricted:
        print(f"FAIL {len(restricted_edges)} edges with a lane not for {vclass} passed, want >= {min_restricted}")
        failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
