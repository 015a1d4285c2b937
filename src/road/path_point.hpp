#pragma once
// One centreline point as a traffic simulator gives it (a vertex of a lane shape),
// with the lane's attributes from this point on.
#include <string>

#include "model/road_constraint.hpp"

namespace advroad {

struct PathPoint {
  double x = 0.0;
  double y = 0.0;
  double speed_limit = 13.89;  // [m/s], holds from this point to the next
  LaneWidths widths{};         // positive half-widths [m], hold from this point on
};

// Throws InputError naming `where` and the bad field unless the point is finite,
// the speed limit positive and both half-widths positive.
void validate_path_point(const PathPoint& point, const std::string& where);

}  // namespace advroad
