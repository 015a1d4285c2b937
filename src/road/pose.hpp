#pragma once
// Poses in the global plane and in the road's Frenet frame.
#include <cmath>
#include <numbers>

namespace advroad {

// A point and a direction in the global frame. For the path, heading is the
// direction of travel; for a car, its yaw. Radians, counter-clockwise from +x.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;
};

// Position relative to the path: arc length s, lateral offset d (positive to the
// left of the direction of travel) and mu = yaw - path heading.
struct FrenetPose {
  double s = 0.0;
  double d = 0.0;
  double mu = 0.0;
};

// Angle wrapped to (-pi, pi].
inline double wrap_angle(double angle) {
  const double wrapped = std::remainder(angle, 2.0 * std::numbers::pi);
  return wrapped <= -std::numbers::pi ? wrapped + 2.0 * std::numbers::pi : wrapped;
}

}  // namespace advroad
