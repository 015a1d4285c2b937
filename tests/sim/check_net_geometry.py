#!/usr/bin/env python3
"""Checks the generated SUMO networks against the design in make_roads.py.

    check_net_geometry.py SUMO_NETS_SOURCE_DIR NET_DIR

- the ego route and the opposite route are connected through internal lanes,
- every lane is 3.0 m wide, one lane per edge,
- on arcs the lane shape is sampled about every metre and three consecutive
  points lie on a circle of the design radius (centre line R, the lane offset by
  half a lane: R + 1.5 outside, R - 1.5 inside),
- road lengths are in the required ranges, bends carry their speed limits,
- the city's side-road junction is a priority junction with the main road major.
Standard library only.
"""

import math
import sys
import xml.etree.ElementTree as ET

failures = []


def check(ok, message):
    if not ok:
        failures.append(message)


def points(shape):
    return [tuple(map(float, p.split(","))) for p in shape.split()]


def three_point_curvatures(shape):
    """Signed curvature of the circle through each three consecutive points."""
    result = []
    for a, b, c in zip(shape, shape[1:], shape[2:]):
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        result.append(2.0 * cross / (math.dist(a, b) * math.dist(b, c) * math.dist(c, a)))
    return result


class Net:
    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.edges = {e.get("id"): e for e in root.iter("edge")}
        self.junctions = {j.get("id"): j for j in root.iter("junction")}
        self.connections = {(c.get("from"), c.get("to")): c for c in root.iter("connection")}

    def lane(self, edge_id):
        lanes = self.edges[edge_id].findall("lane")
        check(len(lanes) == 1, f"{edge_id}: expected one lane, found {len(lanes)}")
        return lanes[0]

    def route_length(self, edge_ids):
        length = 0.0
        for a, b in zip(edge_ids, edge_ids[1:] + [None]):
            length += float(self.lane(a).get("length"))
            if b is not None and (a, b) in self.connections:
                via = self.connections[(a, b)].get("via")
                if via:
                    length += float(self.lane(via.rsplit("_", 1)[0]).get("length"))
        return length


def check_route(net, name, edge_ids):
    for edge_id in edge_ids:
        check(edge_id in net.edges, f"{name}: edge {edge_id} missing")
    for a, b in zip(edge_ids, edge_ids[1:]):
        connection = net.connections.get((a, b))
        check(connection is not None, f"{name}: no connection {a} -> {b}")
        if connection is not None:
            check(connection.get("via") is not None, f"{name}: connection {a} -> {b} has no internal lane")


def check_arc(net, edge_id, expected_radius, turns_left):
    lane = net.lane(edge_id)
    shape = points(lane.get("shape"))
    spacing = [math.dist(a, b) for a, b in zip(shape, shape[1:])]
    check(max(spacing) <= 1.05, f"{edge_id}: shape points {max(spacing):.3f} m apart (want <= 1.05)")
    # The first and last points are where netconvert cut the lane at the junction,
    # on a chord rather than on the arc; judge the interior.
    interior = three_point_curvatures(shape)[1:-1]
    expected = (1.0 if turns_left else -1.0) / expected_radius
    worst = max(abs(k - expected) for k in interior)
    check(worst <= 0.002 * abs(expected),
          f"{edge_id}: curvature off by {worst:.2e} 1/m from {expected:.5f} (R {expected_radius})")


def main():
    sources, net_dir = sys.argv[1], sys.argv[2]
    sys.path.insert(0, sources)
    sys.dont_write_bytecode = True  # no __pycache__ in the source tree
    import make_roads

    half_lane = make_roads.LANE_WIDTH / 2.0
    length_ranges = {"country": (2000.0, math.inf), "city": (600.0, 1200.0)}
    for road in (make_roads.COUNTRY, make_roads.CITY):
        net = Net(f"{net_dir}/{road.name}.net.xml")
        main_route, back_route = make_roads.route_edges(road), make_roads.opposite_edges(road)
        check_route(net, road.name + "_route", main_route)
        check_route(net, road.name + "_back", back_route)
        for edge_id, edge in net.edges.items():
            if edge.get("function") != "internal":
                width = float(net.lane(edge_id).get("width"))
                check(abs(width - make_roads.LANE_WIDTH) < 1e-9, f"{edge_id}: lane width {width}")
        for piece in road.pieces:
            for edge_id in (piece.edge_id, "-" + piece.edge_id):
                speed = float(net.lane(edge_id).get("speed"))
                check(abs(speed - piece.speed_kmh / 3.6) < 1e-3, f"{edge_id}: speed {speed}")
            if piece.radius is None:
                continue
            left = piece.turn_deg > 0
            # The ego's lane is right of the centre line: outside a left bend.
            check_arc(net, piece.edge_id, piece.radius + (half_lane if left else -half_lane), left)
            check_arc(net, "-" + piece.edge_id, piece.radius + (-half_lane if left else half_lane), not left)
        low, high = length_ranges[road.name]
        length = net.route_length(main_route)
        check(low <= length <= high, f"{road.name}: ego route {length:.1f} m outside [{low}, {high}]")
        print(f"{road.name}: ego route {length:.1f} m over {len(main_route)} edges")

    city = Net(f"{net_dir}/city.net.xml")
    junction = city.junctions.get("kn3")
    check(junction is not None and junction.get("type") == "priority", "city: kn3 is not a priority junction")
    through = city.connections.get(("k2", "k3"))
    merge = city.connections.get(("s_in", "k3"))
    check(through is not None and through.get("state") == "M", "city: k2 -> k3 is not the major road")
    check(merge is not None and merge.get("state") == "m", "city: s_in -> k3 does not yield")

    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
