#pragma once
// Shared helpers of the road tests: synthetic polylines and the consistency
// measures the requirements are stated in.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "road/road.hpp"

namespace advroad::test {

// Points every `spacing` metres of arc on a circle of radius R centred at
// (cx, cy), counter-clockwise over `length` metres starting at angle 0.
inline std::vector<PathPoint> circle_points(double radius, double length, double spacing, double cx = 0.0,
                                            double cy = 0.0) {
  std::vector<PathPoint> points;
  const int count = static_cast<int>(std::floor(length / spacing));
  for (int i = 0; i <= count; ++i) {
    const double angle = i * spacing / radius;
    points.push_back({cx + radius * std::cos(angle), cy + radius * std::sin(angle), 13.89, {1.75, 1.75}});
  }
  return points;
}

// A winding road of about `length` metres: straights of 20..150 m and bends of
// R = 60..300 m turning 0.3..1.5 rad, alternating in sign, sampled from the pieces
// at unequal spacing (0.25..3 m apart), as a lane shape might be.
inline std::vector<PathPoint> winding_points(double length, unsigned seed) {
  std::vector<RoadPiece> pieces;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> radius(60.0, 300.0), straight(20.0, 150.0), angle(0.3, 1.5);
  double sign = 1.0;
  for (double total = 0.0; total < length;) {
    const double r = radius(random), arc = angle(random) * r, run = straight(random);
    pieces.push_back(RoadPiece::straight(run, 25.0));
    pieces.push_back(RoadPiece::arc(arc, sign / r, 25.0));
    sign = -sign;
    total += run + arc;
  }
  const auto dense = sample_pieces({1000.0, -2000.0, 0.3}, pieces, 4.0, 0.25);
  std::vector<PathPoint> points;
  std::uniform_int_distribution<int> skip(1, 12);
  for (std::size_t i = 0; i < dense.size(); i += static_cast<std::size_t>(skip(random))) points.push_back(dense[i]);
  if (points.back().x != dense.back().x) points.push_back(dense.back());
  return points;
}

// Cumulative chord length of each point (duplicates add nothing): its s.
inline std::vector<double> chord_lengths(const std::vector<PathPoint>& points) {
  std::vector<double> s(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) {
    s[i] = s[i - 1] + std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
  }
  return s;
}

// Heading change of the geometry over [s0, s1], unwrapped by stepping.
inline double geometry_heading_change(const Road& road, double s0, double s1, double step = 0.5) {
  double total = 0.0;
  double previous = road.pose(s0).heading;
  for (double s = s0 + step;; s += step) {
    const double here = road.pose(std::min(s, s1)).heading;
    total += std::remainder(here - previous, 2.0 * std::numbers::pi);
    previous = here;
    if (s >= s1) break;
  }
  return total;
}

// Integral of kappa over [s0, s1] by Simpson's rule (kappa is a cubic spline:
// with steps well below the knot spacing the error is negligible).
inline double kappa_integral(const Road& road, double s0, double s1, int intervals = 2000) {
  const double h = (s1 - s0) / intervals;
  double sum = road.curvature(s0).kappa + road.curvature(s1).kappa;
  for (int i = 1; i < intervals; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * road.curvature(s0 + i * h).kappa;
  return sum * h / 3.0;
}

// Largest |heading change - integral of kappa| over windows of `window` metres.
inline double worst_heading_mismatch(const Road& road, double window, double stride) {
  double worst = 0.0;
  for (double s = road.start(); s + window <= road.length(); s += stride) {
    worst = std::max(worst, std::abs(geometry_heading_change(road, s, s + window) - kappa_integral(road, s, s + window)));
  }
  return worst;
}

// Largest distance from the input points to the road geometry (each projected
// with its cumulative chord from first_s as the hint).
inline double worst_point_distance(const Road& road, const std::vector<PathPoint>& points, double first_s = 0.0) {
  double worst = 0.0;
  double s = first_s;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) s += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
    const FrenetPose foot = road.project(points[i].x, points[i].y, 0.0, s);
    const Pose2 on_path = road.pose(foot.s);
    worst = std::max(worst, std::hypot(on_path.x - points[i].x, on_path.y - points[i].y));
  }
  return worst;
}

}  // namespace advroad::test
