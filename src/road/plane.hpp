#pragma once
// Vectors of the global plane.
#include <Eigen/Core>

namespace advroad {

// The direction turned a quarter turn counter-clockwise: to the left of travel along
// it, the side of positive lateral offset d.
inline Eigen::Vector2d left_normal(const Eigen::Vector2d& direction) { return {-direction.y(), direction.x()}; }

}  // namespace advroad
