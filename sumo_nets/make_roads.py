#!/usr/bin/env python3
"""Writes the plain-XML SUMO sources of the paper's two test roads.

    python3 make_roads.py [OUTPUT_DIR]     (default: the folder of this script)

For each road (country, city, and city-signal: the city with a traffic light at its
side-road junction) it writes <road>.nod.xml, <road>.edg.xml,
<road>.rou.xml and <road>.sumocfg. netconvert turns the first two into
<road>.net.xml (see CMakeLists.txt / build_nets.sh for the exact command).

A road is a chain of straights and circular arcs laid out like a turtle walk from
(0, 0) heading east. Every piece is its own edge (so a bend can carry a lower speed
limit for SUMO's drivers, who do not slow for curvature), and its shape is sampled
about every SAMPLE_SPACING metres on arcs so that a curvature fit of the lanes sees
the true radius. Each edge `X` has an opposite edge `-X` with the reversed shape;
with SUMO's default spreadType="right" both share the shape as the road's centre
line and each lane lies 1.5 m to the right of it.

Standard library only, deterministic output.
"""

import math
import os
import sys
from dataclasses import dataclass, field

LANE_WIDTH = 3.0       # [m], one lane each way
SAMPLE_SPACING = 1.0   # [m], shape points on arcs
EGO_A_MAX = 1.6        # the ego's combined acceleration bound [m/s^2] (SPEC section 2)

KMH = 1.0 / 3.6

# Background traffic: SUMO passenger cars of the paper's size, default Krauss driver.
VTYPE = ('    <vType id="car" vClass="passenger" length="4.52" width="1.817" minGap="2.5"'
         ' accel="2.6" decel="4.5" sigma="0.5" speedDev="0.1"/>\n')


@dataclass
class Piece:
    """One edge of the main road: a straight (radius None) or an arc."""
    edge_id: str
    length: float            # [m] along the centre line
    speed_kmh: float         # speed limit of the edge (and its opposite)
    radius: float = None     # [m] of the centre line; None for a straight
    turn_deg: float = 0.0    # signed heading change, positive to the left
    note: str = ""


@dataclass
class Road:
    name: str
    pieces: list
    side_roads: list = field(default_factory=list)   # (node index, edge id base, heading_deg, length, speed)
    signals: list = field(default_factory=list)      # node indices with a traffic light


def straight(edge_id, length, speed_kmh, note=""):
    return Piece(edge_id, length, speed_kmh, None, 0.0, note)


def arc(edge_id, radius, turn_deg, speed_kmh, note=""):
    return Piece(edge_id, radius * math.radians(abs(turn_deg)), speed_kmh, radius, turn_deg, note)


COUNTRY = Road("country", [
    # Town, 50 km/h, gentle bends.
    straight("c0", 200.0, 50, "town entry; ego starts here"),
    arc("c1", 120.0, +30.0, 50, "town bend left"),
    straight("c2", 150.0, 50),
    arc("c3", 150.0, -35.0, 50, "town bend right"),
    straight("c4", 150.0, 50, "end of town"),
    # Country, 80 km/h, sweeping bends and one tight turn.
    arc("c5", 400.0, +40.0, 80, "sweeping left"),
    straight("c6", 200.0, 80),
    arc("c7", 300.0, -45.0, 80, "sweeping right"),
    straight("c8", 150.0, 80, "approach to the tight turn"),
    arc("c9", 50.0, +90.0, 40, "tight turn left, lower limit for background traffic"),
    straight("c10", 250.0, 80),
    arc("c11", 350.0, -30.0, 80, "sweeping right"),
    straight("c12", 200.0, 80, "end"),
])

CITY = Road("city", [
    straight("k0", 150.0, 50, "ego starts here"),
    arc("k1", 25.0, +90.0, 25, "first 90 degree bend, left"),
    straight("k2", 120.0, 50, "ends at the side-road junction J"),
    straight("k3", 100.0, 50, "starts at J"),
    arc("k4", 30.0, -90.0, 25, "second 90 degree bend, right"),
    straight("k5", 150.0, 50),
    arc("k6", 35.0, +45.0, 30, "45 degree bend, left"),
    straight("k7", 150.0, 50, "end"),
], side_roads=[
    # A side road joining at the node between k2 and k3 (J), to the east (the
    # ego's right), main road has priority.
    (3, "s", 0.0, 150.0, 50),
])


def sample_piece(start, heading, piece):
    """Points of a piece from its start (excluded) to its end (included) and the end heading."""
    x0, y0 = start
    if piece.radius is None:
        end = (x0 + piece.length * math.cos(heading), y0 + piece.length * math.sin(heading))
        return [end], heading
    side = 1.0 if piece.turn_deg > 0 else -1.0
    centre = (x0 - side * piece.radius * math.sin(heading), y0 + side * piece.radius * math.cos(heading))
    turn = math.radians(piece.turn_deg)
    count = max(2, math.ceil(piece.length / SAMPLE_SPACING))
    points = []
    for i in range(1, count + 1):
        h = heading + turn * i / count
        points.append((centre[0] + side * piece.radius * math.sin(h), centre[1] - side * piece.radius * math.cos(h)))
    return points, heading + turn


def lay_out(road):
    """Node positions, per-edge shapes (node to node) and the heading at each node."""
    nodes, shapes, headings = [(0.0, 0.0)], [], [0.0]
    heading = 0.0
    for piece in road.pieces:
        points, heading = sample_piece(nodes[-1], heading, piece)
        shapes.append([nodes[-1]] + points)
        nodes.append(points[-1])
        headings.append(heading)
    return nodes, shapes, headings


def fmt(points):
    return " ".join(f"{x:.6f},{y:.6f}" for x, y in points)


# The city road with a traffic light at the side-road junction J (SPEC 8.2): its own
# network, so the city's gated baselines stay as they are. netconvert writes the
# light's default program; a scenario may load its own (scenarios/city-traffic.yaml).
CITY_SIGNAL = Road("city-signal", CITY.pieces, CITY.side_roads, signals=[3])


def node_id(road, index):
    """Nodes along the main road, named after its edges' letter: cn0.. / kn0.."""
    return f"{road.pieces[0].edge_id[0]}n{index}"


def side_road_geometry(road, nodes, side):
    index, base, heading_deg, length, _ = side
    jx, jy = nodes[index]
    h = math.radians(heading_deg)
    return (jx, jy), (jx + length * math.cos(h), jy + length * math.sin(h))


def write_nodes(road, nodes, path):
    with open(path, "w") as out:
        out.write(f'<?xml version="1.0" encoding="UTF-8"?>\n<!-- {road.name} road: written by make_roads.py -->\n')
        out.write('<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
                  ' xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">\n')
        last = len(nodes) - 1
        for i, (x, y) in enumerate(nodes):
            kind = "dead_end" if i in (0, last) else "traffic_light" if i in road.signals else "priority"
            out.write(f'    <node id="{node_id(road, i)}" x="{x:.6f}" y="{y:.6f}" type="{kind}"/>\n')
        for side in road.side_roads:
            _, far = side_road_geometry(road, nodes, side)
            out.write(f'    <node id="{side[1]}n_end" x="{far[0]:.6f}" y="{far[1]:.6f}" type="dead_end"/>\n')
        out.write('</nodes>\n')


def edge_line(edge_id, src, dst, speed_kmh, shape, priority, note=""):
    comment = f"  <!-- {note} -->" if note else ""
    return (f'    <edge id="{edge_id}" from="{src}" to="{dst}" priority="{priority}" numLanes="1"'
            f' speed="{speed_kmh * KMH:.4f}" width="{LANE_WIDTH:.2f}" shape="{fmt(shape)}"/>{comment}\n')


def write_edges(road, shapes, nodes, path):
    with open(path, "w") as out:
        out.write(f'<?xml version="1.0" encoding="UTF-8"?>\n<!-- {road.name} road: written by make_roads.py.'
                  f' Edge X runs along the ego route, -X is the opposite direction. -->\n')
        out.write('<edges xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
                  ' xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/edges_file.xsd">\n')
        for i, (piece, shape) in enumerate(zip(road.pieces, shapes)):
            a, b = node_id(road, i), node_id(road, i + 1)
            out.write(edge_line(piece.edge_id, a, b, piece.speed_kmh, shape, 3, piece.note))
            out.write(edge_line("-" + piece.edge_id, b, a, piece.speed_kmh, shape[::-1], 3))
        for side in road.side_roads:
            index, base, _, _, speed = side
            near, far = side_road_geometry(road, nodes, side)
            j, end = node_id(road, index), f"{base}n_end"
            out.write(edge_line(f"{base}_in", end, j, speed, [far, near], 1, "side road towards the junction"))
            out.write(edge_line(f"{base}_out", j, end, speed, [near, far], 1, "side road away from the junction"))
        out.write('</edges>\n')


def route_edges(road):
    return [p.edge_id for p in road.pieces]


def opposite_edges(road):
    return ["-" + p.edge_id for p in reversed(road.pieces)]


def offset_of(road, edge_id):
    """Distance along the ego route to the start of an edge."""
    distance = 0.0
    for p in road.pieces:
        if p.edge_id == edge_id:
            return distance
        distance += p.length
    raise KeyError(edge_id)


# Background traffic, per road: (depart time, XML). Vehicles ahead of the ego leave
# 80-150 m of road in front of its start (c0/k0 at 0 m); followers start after a
# delay so the plugin can insert `ego` on the first edge first.
def country_traffic(road):
    main, opposite = route_edges(road), opposite_edges(road)
    town_back = opposite[opposite.index("-c4"):]
    items = [
        (0.0, f'    <vehicle id="ahead0" type="car" route="country_route" depart="0.00" departPos="90" departSpeed="0"/>\n'),
        (0.0, f'    <vehicle id="ahead1" type="car" route="country_route" depart="0.00" departPos="150" departSpeed="0"/>\n'),
        (0.0, f'    <vehicle id="oncoming_c2" type="car" depart="0.00" departPos="20" departSpeed="max">'
              f'<route edges="{" ".join(opposite[opposite.index("-c2"):])}"/></vehicle>\n'),
        (0.0, f'    <vehicle id="oncoming_c8" type="car" depart="0.00" departPos="50" departSpeed="max">'
              f'<route edges="{" ".join(opposite[opposite.index("-c8"):])}"/></vehicle>\n'),
        (0.0, f'    <flow id="oncoming_far" type="car" route="country_back" begin="0.00" end="3600.00" period="25.00"'
              f' departSpeed="max"/>\n'),
        (5.0, f'    <flow id="oncoming_town" type="car" begin="5.00" end="3600.00" period="30.00" departSpeed="max">'
              f'<route edges="{" ".join(town_back)}"/></flow>\n'),
        (20.0, f'    <flow id="followers" type="car" route="country_route" begin="20.00" end="3600.00" period="35.00"'
               f' departSpeed="max"/>\n'),
    ]
    return items


def city_traffic(road):
    main, opposite = route_edges(road), opposite_edges(road)
    up_to_j, from_j = main[:main.index("k3")], main[main.index("k3"):]
    back_to_j, back_from_j = opposite[:opposite.index("-k2")], opposite[opposite.index("-k2"):]
    items = [
        (0.0, f'    <vehicle id="ahead0" type="car" route="{road.name}_route" depart="0.00" departPos="90" departSpeed="0"/>\n'),
        (0.0, f'    <vehicle id="ahead1" type="car" route="{road.name}_route" depart="0.00" departPos="140" departSpeed="0"/>\n'),
        (0.0, f'    <vehicle id="oncoming_k5" type="car" depart="0.00" departPos="30" departSpeed="max">'
              f'<route edges="{" ".join(opposite[opposite.index("-k5"):])}"/></vehicle>\n'),
        (0.0, f'    <flow id="oncoming" type="car" route="{road.name}_back" begin="0.00" end="3600.00" period="20.00"'
              f' departSpeed="max"/>\n'),
        (3.0, f'    <flow id="side_right_turn" type="car" begin="3.00" end="3600.00" period="40.00" departSpeed="max">'
              f'<route edges="s_in {" ".join(from_j)}"/></flow>\n'),
        (10.0, f'    <flow id="side_left_turn" type="car" begin="10.00" end="3600.00" period="45.00" departSpeed="max">'
               f'<route edges="s_in {" ".join(back_from_j)}"/></flow>\n'),
        (12.0, f'    <flow id="oncoming_into_side" type="car" begin="12.00" end="3600.00" period="60.00"'
               f' departSpeed="max"><route edges="{" ".join(back_to_j)} s_out"/></flow>\n'),
        (15.0, f'    <flow id="followers" type="car" route="{road.name}_route" begin="15.00" end="3600.00" period="30.00"'
               f' departSpeed="max"/>\n'),
        (40.0, f'    <flow id="followers_into_side" type="car" begin="40.00" end="3600.00" period="70.00"'
               f' departSpeed="max"><route edges="{" ".join(up_to_j)} s_out"/></flow>\n'),
    ]
    return items


def write_routes(road, traffic, path):
    with open(path, "w") as out:
        out.write(f'<?xml version="1.0" encoding="UTF-8"?>\n<!-- {road.name} road background traffic:'
                  f' written by make_roads.py. The plugin adds `ego` on {road.name}_route. -->\n')
        out.write('<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
                  ' xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">\n')
        out.write(VTYPE)
        out.write(f'    <route id="{road.name}_route" edges="{" ".join(route_edges(road))}"/>\n')
        out.write(f'    <route id="{road.name}_back" edges="{" ".join(opposite_edges(road))}"/>\n')
        for _, xml in sorted(traffic, key=lambda item: item[0]):
            out.write(xml)
        out.write('</routes>\n')


def write_config(road, path):
    with open(path, "w") as out:
        out.write(f'<?xml version="1.0" encoding="UTF-8"?>\n<!-- For sumo-gui: open from the build tree'
                  f' (build/sumo_nets), where {road.name}.net.xml is generated. -->\n')
        out.write('<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
                  ' xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/sumoConfiguration.xsd">\n')
        out.write(f'    <input>\n        <net-file value="{road.name}.net.xml"/>\n'
                  f'        <route-files value="{road.name}.rou.xml"/>\n    </input>\n')
        out.write('    <time>\n        <step-length value="0.05"/>\n    </time>\n')
        out.write('    <processing>\n        <lateral-resolution value="0.8"/>\n    </processing>\n')
        out.write('</configuration>\n')


def check_bend_limits(road):
    """A bend's lowered speed limit (meant for SUMO's drivers) must not bind the ego
    more than its own a_max does."""
    for i, p in enumerate(road.pieces):
        neighbours = road.pieces[max(0, i - 1):i] + road.pieces[i + 1:i + 2]
        if p.radius is None or p.speed_kmh >= max(n.speed_kmh for n in neighbours):
            continue
        # The ego drives the right lane: outside a left bend, inside a right bend.
        lane_radius = p.radius + (LANE_WIDTH / 2 if p.turn_deg > 0 else -LANE_WIDTH / 2)
        comfort = math.sqrt(EGO_A_MAX * lane_radius)
        if p.speed_kmh * KMH < comfort:
            raise SystemExit(f"{road.name}: edge {p.edge_id} limit {p.speed_kmh} km/h is below the ego's"
                             f" sqrt(a_max R) = {comfort / KMH:.1f} km/h")


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(out_dir, exist_ok=True)
    for road, traffic in ((COUNTRY, country_traffic), (CITY, city_traffic), (CITY_SIGNAL, city_traffic)):
        check_bend_limits(road)
        nodes, shapes, _ = lay_out(road)
        base = os.path.join(out_dir, road.name)
        write_nodes(road, nodes, base + ".nod.xml")
        write_edges(road, shapes, nodes, base + ".edg.xml")
        write_routes(road, traffic(road), base + ".rou.xml")
        write_config(road, base + ".sumocfg")
        total = sum(p.length for p in road.pieces)
        print(f"{road.name}: {len(road.pieces)} edges, {total:.1f} m along the centre line")


if __name__ == "__main__":
    main()
