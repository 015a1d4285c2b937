// Road from a polyline: curvature of sampled circles, fidelity to the points,
// heading/curvature consistency, joints and corners, and degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "model/error.hpp"
#include "road/road.hpp"
#include "road_test_support.hpp"

namespace advroad {
namespace {

using test::circle_points;

struct PeakStats {
  double worst_relative_error = 0.0;
  double worst_point_distance = 0.0;
};

class CircleCurvature : public ::testing::TestWithParam<double> {};

// A circle sampled every metre keeps its curvature within 2 % away from the ends
// (15 m from each: the fit's free ends are not a bend's middle).
TEST_P(CircleCurvature, PeakWithinTwoPercent) {
  const double radius = GetParam();
  const double length = std::min(1.8 * std::numbers::pi * radius, 400.0);
  const auto points = circle_points(radius, length, 1.0);
  const Road road = Road::from_polyline(points);
  double worst = 0.0;
  for (double s = 15.0; s <= road.length() - 15.0; s += 0.05) {
    worst = std::max(worst, std::abs(road.curvature(s).kappa * radius - 1.0));
  }
  const double distance = test::worst_point_distance(road, points);
  const double mismatch = test::worst_heading_mismatch(road, 50.0, 5.0);
  std::cout << "R = " << radius << " m: worst relative kappa error " << worst << ", worst point distance "
            << distance << " m, worst 50 m heading mismatch " << mismatch << " rad\n";
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(distance, 0.02);
  EXPECT_LT(mismatch, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Radii, CircleCurvature, ::testing::Values(15.0, 25.0, 40.0, 200.0));

// Same with SUMO's 1 cm rounding of coordinates and irregular spacing 0.5..2 m.
TEST(PolylineRoad, RoundedIrregularCircleKeepsCurvature) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> spacing(0.5, 2.0);
  const double radius = 40.0;
  std::vector<PathPoint> points;
  for (double arc = 0.0; arc < 200.0; arc += spacing(random)) {
    const double angle = arc / radius;
    points.push_back({std::round(100.0 * radius * std::cos(angle)) / 100.0,
                      std::round(100.0 * radius * std::sin(angle)) / 100.0, 13.89, {}});
  }
  const Road road = Road::from_polyline(points);
  double worst = 0.0;
  for (double s = 15.0; s <= road.length() - 15.0; s += 0.1) {
    worst = std::max(worst, std::abs(road.curvature(s).kappa * radius - 1.0));
  }
  std::cout << "rounded irregular R = 40: worst relative kappa error " << worst << "\n";
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(test::worst_point_distance(road, points), 0.02);
}

// A straight running into an arc (curvature step at the joint): bounded, smooth,
// reaches the arc's curvature and the geometry stays on the points.
TEST(PolylineRoad, StraightToArcJoint) {
  const double radius = 25.0;
  std::vector<PathPoint> points;
  for (int i = -40; i < 0; ++i) points.push_back({static_cast<double>(i), -radius, 13.89, {}});
  for (const PathPoint& p : circle_points(radius, 60.0, 1.0, 0.0, 0.0)) {
    // Rotate the circle so it starts at (0, -R) heading +x.
    points.push_back({p.y, -p.x, 13.89, {}});
  }
  const Road road = Road::from_polyline(points);
  double peak = 0.0;
  double steepest = 0.0;
  for (double s = 0.0; s <= road.length(); s += 0.05) {
    const CurvatureSample k = road.curvature(s);
    ASSERT_TRUE(std::isfinite(k.kappa) && std::isfinite(k.dkappa) && std::isfinite(k.ddkappa));
    peak = std::max(peak, std::abs(k.kappa));
    steepest = std::max(steepest, std::abs(k.dkappa));
  }
  std::cout << "straight->arc R = 25: peak kappa " << peak << " (1/R = " << 1.0 / radius << "), max |dkappa| "
            << steepest << ", point distance " << test::worst_point_distance(road, points) << " m\n";
  EXPECT_NEAR(road.curvature(70.0).kappa * radius, 1.0, 0.02);
  EXPECT_NEAR(road.curvature(20.0).kappa, 0.0, 1e-3);
  EXPECT_LT(peak, 1.1 / radius);  // no overshoot worth the name
  EXPECT_LT(test::worst_point_distance(road, points), 0.02);
  EXPECT_LT(test::worst_heading_mismatch(road, 50.0, 2.0), 0.01);
}

// Two straight segments meeting at 30 degrees (as at a junction), given as the
// three vertices only or densely sampled: kappa is bounded and smooth, the total
// turn is 30 degrees and heading and kappa agree.
TEST(PolylineRoad, SharpCornerGivesBoundedSmoothCurvature) {
  const double turn = std::numbers::pi / 6.0;
  for (const double spacing : {50.0, 1.0}) {
    std::vector<PathPoint> points;
    for (double s = 0.0; s <= 50.0; s += spacing) points.push_back({s - 50.0, 0.0, 13.89, {}});
    for (double s = spacing; s <= 50.0; s += spacing) points.push_back({s * std::cos(turn), s * std::sin(turn), 13.89, {}});
    const Road road = Road::from_polyline(points);
    double peak = 0.0, steepest = 0.0, sharpest = 0.0;
    for (double s = 0.0; s <= road.length(); s += 0.01) {
      const CurvatureSample k = road.curvature(s);
      ASSERT_TRUE(std::isfinite(k.kappa) && std::isfinite(k.dkappa) && std::isfinite(k.ddkappa));
      peak = std::max(peak, std::abs(k.kappa));
      steepest = std::max(steepest, std::abs(k.dkappa));
      sharpest = std::max(sharpest, std::abs(k.ddkappa));
    }
    const FrenetPose corner = road.project(0.0, 0.0, 0.0, 50.0);
    const double heading_change = test::geometry_heading_change(road, 5.0, road.length() - 5.0);
    std::cout << "30 deg corner, vertex spacing " << spacing << " m: peak kappa " << peak << ", max |dkappa| "
              << steepest << ", max |ddkappa| " << sharpest << ", corner cut " << std::abs(corner.d)
              << " m, heading change " << heading_change << "\n";
    EXPECT_LT(peak, 0.25);  // within what the car can steer (~0.23 1/m)
    EXPECT_LT(steepest, 0.2);
    EXPECT_NEAR(heading_change, turn, 1e-3);
    EXPECT_NEAR(test::kappa_integral(road, 5.0, road.length() - 5.0), turn, 1e-3);
    EXPECT_LT(std::abs(corner.d), 0.25);
    EXPECT_LT(test::worst_heading_mismatch(road, 50.0, 1.0), 0.01);
  }
}

// A winding road of 5 km (alternating bends R = 60..300 m, joined by straights)
// given as unevenly spaced points: no drift, the geometry stays within 2 cm of
// every point, and heading agrees with kappa over every 50 m window.
TEST(PolylineRoad, LongRoadDoesNotDrift) {
  const auto points = test::winding_points(5000.0, 3);
  const Road road = Road::from_polyline(points);
  const double distance = test::worst_point_distance(road, points);
  const double mismatch = test::worst_heading_mismatch(road, 50.0, 25.0);
  std::cout << "5 km road: " << points.size() << " points, worst point distance " << distance
            << " m, worst 50 m heading mismatch " << mismatch << " rad\n";
  EXPECT_LT(distance, 0.02);
  EXPECT_LT(mismatch, 0.01);
}

// Duplicates are dropped (their attributes still apply), tiny segments and
// uneven spacing do not disturb the curvature.
TEST(PolylineRoad, DuplicatesAndShortSegments) {
  auto points = circle_points(30.0, 100.0, 2.0);
  std::vector<PathPoint> messy;
  for (std::size_t i = 0; i < points.size(); ++i) {
    messy.push_back(points[i]);
    if (i % 5 == 0) messy.push_back(points[i]);  // exact duplicate
    if (i % 7 == 3 && i + 1 < points.size()) {   // a 5 mm segment
      PathPoint near = points[i];
      near.x += 0.005 * (points[i + 1].x - points[i].x) / 2.0;
      near.y += 0.005 * (points[i + 1].y - points[i].y) / 2.0;
      messy.push_back(near);
    }
  }
  const Road clean = Road::from_polyline(points);
  const Road road = Road::from_polyline(messy);
  EXPECT_NEAR(road.length(), clean.length(), 1e-3);
  for (double s = 15.0; s <= road.length() - 15.0; s += 0.1) {
    ASSERT_NEAR(road.curvature(s).kappa * 30.0, 1.0, 0.02) << "s = " << s;
  }
}

TEST(PolylineRoad, AttributesArePiecewiseConstantFromEachPoint) {
  std::vector<PathPoint> points = {{0, 0, 10.0, {1.5, 1.6}}, {10, 0, 20.0, {2.0, 2.1}}, {10, 0, 30.0, {2.5, 2.6}},
                                   {20, 0, 30.0, {2.5, 2.6}}};
  const Road road = Road::from_polyline(points);
  EXPECT_DOUBLE_EQ(road.length(), 20.0);
  EXPECT_DOUBLE_EQ(road.speed_limit(5.0), 10.0);
  EXPECT_DOUBLE_EQ(road.speed_limit(10.0), 30.0);  // the duplicate's attributes win at its s
  EXPECT_DOUBLE_EQ(road.speed_limit(15.0), 30.0);
  EXPECT_DOUBLE_EQ(road.speed_limit(-5.0), 10.0);
  EXPECT_DOUBLE_EQ(road.speed_limit(50.0), 30.0);
  EXPECT_DOUBLE_EQ(road.widths(5.0).left, 1.5);
  EXPECT_DOUBLE_EQ(road.widths(5.0).right, 1.6);
  EXPECT_DOUBLE_EQ(road.widths(12.0).right, 2.6);
}

// Degenerate and bad input: a clear InputError naming the problem, never NaN.
TEST(PolylineRoad, DegenerateInputIsRejected) {
  const auto message_of = [](const std::vector<PathPoint>& points) {
    try {
      (void)Road::from_polyline(points);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of({}).find("at least two distinct points"), std::string::npos);
  EXPECT_NE(message_of({{1, 2, 10, {}}}).find("at least two distinct points"), std::string::npos);
  EXPECT_NE(message_of({{1, 2, 10, {}}, {1, 2, 10, {}}}).find("1 distinct"), std::string::npos);
  EXPECT_NE(message_of({{0, 0, 10, {}}, {NAN, 2, 10, {}}}).find("polyline point 1: coordinates"), std::string::npos);
  EXPECT_NE(message_of({{0, 0, -3, {}}, {1, 2, 10, {}}}).find("speed limit must be positive"), std::string::npos);
  EXPECT_NE(message_of({{0, 0, 10, {0.0, 1.0}}, {1, 2, 10, {}}}).find("left half-width"), std::string::npos);
  EXPECT_THROW((void)Road::from_polyline(circle_points(20, 30, 1), RoadOptions{.knot_spacing = -1}), InputError);
  EXPECT_THROW((void)Road::from_polyline(circle_points(20, 30, 1), RoadOptions{.refit_length = 1.0}), InputError);
}

// The shortest roads still give finite, sensible values everywhere.
TEST(PolylineRoad, TwoPointRoadsAreFinite) {
  for (const double length : {0.01, 0.3, 100.0}) {
    const Road road = Road::from_polyline(std::vector<PathPoint>{{5, 5, 10, {}}, {5 + length, 5, 10, {}}});
    EXPECT_NEAR(road.length(), length, 1e-12);
    for (double s = -1.0; s <= length + 1.0; s += length / 10.0) {
      const CurvatureSample k = road.curvature(s);
      EXPECT_NEAR(k.kappa, 0.0, 1e-9);
      EXPECT_TRUE(std::isfinite(k.dkappa) && std::isfinite(k.ddkappa));
      const Pose2 p = road.pose(s);
      EXPECT_NEAR(p.y, 5.0, 1e-9);
      EXPECT_NEAR(p.heading, 0.0, 1e-9);
    }
    EXPECT_NEAR(road.max_abs_curvature(0.0, length), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace advroad
