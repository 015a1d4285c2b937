#pragma once
// Vehicles inside a junction on another connection's internal lane that stand in the
// ego's path (SPEC 8.2): the leader search follows the ego's own route lanes, so a
// car from the same approach lane waiting inside the junction to turn, whose body
// reaches over the ego's straight internal lane, would not be seen. These are the
// lanes to look at and the rule that decides whether such a car blocks the path.
#include <optional>
#include <string>
#include <vector>

#include "road/road.hpp"
#include "route_lanes.hpp"
#include "sumo_api.hpp"

namespace advroad {

// A vehicle's rectangle: its front bumper centre, heading (math convention, radians,
// 0 = +x) and size [m].
struct Footprint {
  sumo::Point front;
  double yaw = 0.0;
  double length = 0.0, width = 0.0;
};

// Where a footprint blocks the path: the nearest and farthest path s of its part
// within the band, and its speed along the path.
struct PathBlock {
  double begin_s = 0.0, end_s = 0.0;
  double heading_cos = 1.0;  // cos of its heading against the path's there
};

// [m] a footprint blocks the path when part of it lies within the ego's half width
// plus this margin of the reference path.
inline constexpr double kJunctionBandMarginM = 0.3;

// The part of `footprint` within `band_half_width` of the road's reference path
// (points along its outline, projected onto the road from `s_hint`; a rectangle whose
// outline lies on both sides of the band, across it, blocks all of its extent). None
// when it keeps clear of the band, or projects far from the hint (another branch).
std::optional<PathBlock> footprint_on_path(const Road& road, const Footprint& footprint, double band_half_width,
                                           double s_hint);

// The internal lanes of the junction that an internal lane of the ego's route passes
// whose vehicles may stand in its path: the other connections' internal lanes from
// the same approach lane (and the internal lanes they continue on, where a turning
// car waits), and the lanes SUMO lists as crossing or merging with the ego's
// (Lane::getInternalFoes). The ego's own route lanes are left out (the leader search
// covers them). `internal_lane`: the ego's; `approach_lane`: the edge lane before it.
std::vector<std::string> junction_neighbour_lanes(sumo::SumoApi& api, const sumo::RouteLanes& lanes,
                                                  const std::string& approach_lane, const std::string& internal_lane);

}  // namespace advroad
