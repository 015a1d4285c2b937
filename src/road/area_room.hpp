#pragma once
// Room inside a drivable area given as a polygon (a junction's outline, SPEC 8.4):
// how far a reference point may move across the road and still keep the car's half
// width inside it, and how far the area reaches across the road from a point.
#include <span>

#include <Eigen/Core>

namespace advroad {

// Whether p lies inside the closed polygon (even-odd rule; the last point may repeat
// the first).
bool inside_polygon(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& p);

// Distance from p to the polygon's outline.
double distance_to_outline(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& p);

// The largest t in [0, cap] such that every point c + u d, 0 <= u <= t (on a grid of
// `step`, and t itself), lies inside the polygon at least `clearance` from its
// outline; 0 when c itself does not. `d` is a unit vector.
double room_along(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& c, const Eigen::Vector2d& d,
                  double clearance, double cap, double step = 0.05);

// Distance from p along the unit vector d to the first crossing of the outline; 0 when
// p is outside the polygon.
double reach_along(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& p, const Eigen::Vector2d& d);

}  // namespace advroad
