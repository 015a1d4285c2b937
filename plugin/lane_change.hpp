#pragma once
// The reference path of a lane change within one edge (SPEC 8.3): the path leaves
// the centre of lane A and reaches the centre of lane B along
//   p(x) = A(x) + w(t) (B(x) - A(x)),  t = (x - x0) / (x1 - x0) in [0, 1],
//   w(t) = 10 t^3 - 15 t^4 + 6 t^5  (quintic smoothstep: w, w', w'' continuous, with
//   w' = w'' = 0 at both ends),
// where A(x), B(x) are the lanes' centres at the same fraction x of their lengths.
// Between parallel lanes the lateral offset d = w(t) |B - A| is C^2 in s. Over the
// change the corridor is the union of both lanes: measured from p, the half-width
// towards B is (1 - w) |B - A| + h_B, away from B it is w |B - A| + h_A (the lane
// edges stay where SUMO has them). Before x0 the path is lane A, after x1 lane B.
#include <string>
#include <vector>

#include "road/path_point.hpp"
#include "sumo_api.hpp"

namespace advroad::sumo {

struct LaneChangeOptions {
  double duration_s = 4.0;    // [s] of travel at the lane's speed limit, at least 2
  double min_length_m = 40.0;  // [m] the change is never shorter
  double margin_m = 5.0;       // [m] kept from the edge's start and end
  void validate() const;       // InputError naming the bad option
};

struct LaneGeometry {
  std::string lane;
  std::vector<Point> shape;
  double half_width = 0.0;   // [m]
  double speed_limit = 0.0;  // [m/s]
};

struct LaneChangePath {
  // The path on lane A's span (its start up to the middle of the change) and on
  // lane B's (from the middle on): the middle point ends one and starts the other.
  std::vector<PathPoint> on_from, on_to;
  double start_m = 0.0, end_m = 0.0;  // [m] the change along lane A's shape
  double to_split_m = 0.0;            // [m] the middle of the change along lane B's shape
};

// The change's length at speed limit v: max(duration_s v, min_length_m) per lane
// crossed.
double lane_change_length(const LaneChangeOptions& options, double speed_limit, int lanes_crossed);

// The change from `from` to `to` (`to_left`: B lies left of A), placed as early on
// the edge as the margin allows, so it ends well before the edge's end, where the
// route goes on from B only. InputError naming the edge and both lanes when the
// edge is too short for it.
LaneChangePath plan_lane_change(const LaneGeometry& from, const LaneGeometry& to, bool to_left, int lanes_crossed,
                                const std::string& edge, const LaneChangeOptions& options);

// The quintic smoothstep w(t) above and its first two derivatives, t clamped to [0, 1].
double smoothstep5(double t);
double smoothstep5_d1(double t);
double smoothstep5_d2(double t);

// The point `distance` metres along a polyline (clamped to its ends).
Point point_along(const std::vector<Point>& shape, double distance);

}  // namespace advroad::sumo
