#pragma once
// The internal junction lanes of a route that SUMO 1.15's moveToXY (keepRoute = 1)
// never maps a vehicle to, and where on one of them a point lies, so that the ego
// can be placed there with moveTo (a lane and a position along it) instead.
//
// With keepRoute = 1 moveToXY looks for the closest lane among the route's edges
// and, between two of them, the internal edges MSEdge::getInternalFollowingEdge
// gives: from the incoming edge, the via lane of the first link to the next edge of
// its lowest-indexed lane that has one, then the same from that internal edge, until
// a link without a via lane (moveToXY passes no vehicle class there, so the lanes'
// permissions play no part).
// Every one of those links starts on the edge's first lane that has one. A junction
// crossed from another lane through a split internal lane (two internal lanes in a
// row: ':1_3_1' then ':1_6_0' at junction 1 of SUMO's Bologna network) leaves the
// second internal lane off that chain: moveToXY holds the vehicle at the end of the
// first one and puts it on the next edge once the front is nearer that edge.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "route_lanes.hpp"
#include "sumo_api.hpp"

namespace advroad::sumo {

// The internal lanes of `spans` (a route's lanes in driving order, route_lanes.hpp)
// that moveToXY with keepRoute = 1 does not search.
std::set<std::string> internal_lanes_hidden_from_xy(SumoApi& api, const std::vector<LaneSpan>& spans);

// The edge of a lane id (SUMO's convention edge_index; internal lanes too).
std::string edge_of_lane(const std::string& lane);

// How far along `shape` the foot of `point` lies, when it falls strictly inside the
// polyline (not on its first or last point, nor beyond them), and how far from it.
struct ShapeFoot {
  double along = 0.0;     // [m] along the polyline
  double distance = 0.0;  // [m] from the polyline
};
std::optional<ShapeFoot> foot_inside(const std::vector<Point>& shape, Point point);

}  // namespace advroad::sumo
