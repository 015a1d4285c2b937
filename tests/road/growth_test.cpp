// Growing the road while driving (extend) and forgetting it behind (trim_before).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "model/error.hpp"
#include "road/road.hpp"
#include "road_test_support.hpp"

namespace advroad {
namespace {

std::vector<PathPoint> slice(const std::vector<PathPoint>& points, std::size_t first, std::size_t last) {
  return {points.begin() + static_cast<std::ptrdiff_t>(first),
          points.begin() + static_cast<std::ptrdiff_t>(std::min(last, points.size()))};
}

// Extending in chunks: s of the known points never changes, kappa and pose
// before old end - refit_length are untouched, and the grown road is the road
// fitted in one go to within a small tolerance.
TEST(RoadGrowth, ExtendChangesOnlyNearTheOldEnd) {
  const auto points = test::winding_points(1500.0, 21);
  const auto chord = test::chord_lengths(points);
  Road road = Road::from_polyline(slice(points, 0, 40));
  double worst_far_change = 0.0, worst_near_change = 0.0;
  for (std::size_t next = 40; next < points.size(); next += 25) {
    const double old_end = road.length();
    const Road before = road;
    EXPECT_EQ(road.extend(slice(points, next, next + 25)), std::min<std::size_t>(25, points.size() - next));
    EXPECT_NEAR(road.length(), chord[std::min(next + 25, points.size()) - 1], 1e-9);
    const double unchanged_until = old_end - road.options().refit_length;
    for (double s = std::max(0.0, unchanged_until - 30.0); s < old_end; s += 0.1) {
      const double change = std::abs(road.curvature(s).kappa - before.curvature(s).kappa);
      if (s < unchanged_until) {
        worst_far_change = std::max(worst_far_change, change);
        const Pose2 a = road.pose(s), b = before.pose(s);
        ASSERT_EQ(a.x, b.x);
        ASSERT_EQ(a.heading, b.heading);
      } else {
        worst_near_change = std::max(worst_near_change, change);
      }
    }
  }
  const Road one_shot = Road::from_polyline(points);
  double worst_difference = 0.0;
  for (double s = 0.0; s <= road.length(); s += 0.1) {
    worst_difference = std::max(worst_difference, std::abs(road.curvature(s).kappa - one_shot.curvature(s).kappa));
  }
  std::cout << "extend: kappa change before old end - refit_length " << worst_far_change << ", within it "
            << worst_near_change << "; grown vs one-shot kappa " << worst_difference << " 1/m\n";
  EXPECT_EQ(worst_far_change, 0.0);
  EXPECT_LT(worst_difference, 5e-4);
  EXPECT_NEAR(road.length(), one_shot.length(), 1e-9);
  EXPECT_LT(test::worst_point_distance(road, points), 0.02);
  EXPECT_LT(test::worst_heading_mismatch(road, 50.0, 10.0), 0.01);
}

TEST(RoadGrowth, ExtendDropsDuplicatesAndKeepsTheirAttributes) {
  Road road = Road::from_polyline(std::vector<PathPoint>{{0, 0, 10, {}}, {30, 0, 10, {}}});
  EXPECT_EQ(road.extend(std::vector<PathPoint>{{30, 0, 20, {}}}), 0u);
  EXPECT_DOUBLE_EQ(road.length(), 30.0);
  EXPECT_EQ(road.extend(std::vector<PathPoint>{{30, 0, 20, {}}, {60, 0, 20, {}}, {60, 0, 20, {}}}), 1u);
  EXPECT_DOUBLE_EQ(road.length(), 60.0);
  EXPECT_DOUBLE_EQ(road.speed_limit(29.0), 10.0);
  EXPECT_DOUBLE_EQ(road.speed_limit(30.0), 20.0);
  EXPECT_NEAR(road.pose(45.0).y, 0.0, 1e-9);
}

// A bad point is reported and leaves the road as it was.
TEST(RoadGrowth, BadExtensionLeavesTheRoadUnchanged) {
  Road road = Road::from_polyline(std::vector<PathPoint>{{0, 0, 10, {}}, {30, 0, 10, {}}});
  try {
    road.extend(std::vector<PathPoint>{{40, 0, 10, {}}, {50, 0, -1, {}}});
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("extension point 1: speed limit"), std::string::npos);
  }
  EXPECT_DOUBLE_EQ(road.length(), 30.0);
  EXPECT_EQ(road.extend(std::vector<PathPoint>{{40, 0, 10, {}}}), 1u);
  EXPECT_DOUBLE_EQ(road.length(), 40.0);
}

// Trimming keeps s and everything from start() on.
TEST(RoadGrowth, TrimKeepsSValues) {
  const auto points = test::winding_points(1000.0, 4);
  Road road = Road::from_polyline(points);
  const Road full = road;
  road.trim_before(400.0);
  EXPECT_GT(road.start(), 399.0);
  EXPECT_LE(road.start(), 400.0);
  EXPECT_LT(road.stored_intervals(), full.stored_intervals() * 0.7);
  for (double s = road.start(); s <= road.length(); s += 0.7) {
    ASSERT_EQ(road.curvature(s).kappa, full.curvature(s).kappa);
    ASSERT_EQ(road.pose(s).x, full.pose(s).x);
    ASSERT_EQ(road.speed_limit(s), full.speed_limit(s));
  }
  EXPECT_EQ(road.max_abs_curvature(0.0, 500.0), full.max_abs_curvature(road.start(), 500.0));
  EXPECT_EQ(road.curvature(100.0).kappa, road.curvature(road.start()).kappa);
  const Pose2 car = full.to_global(600.0, 0.5, 0.02);
  const FrenetPose back = road.project(car.x, car.y, car.heading, 598.0);
  EXPECT_NEAR(back.s, 600.0, 1e-6);
  EXPECT_NEAR(back.d, 0.5, 1e-6);
  // Never trims what a later extend() may refit.
  road.trim_before(1e9);
  EXPECT_LT(road.start(), road.length() - road.options().refit_length);
}

// A 10 km drive: the road ahead is seen up to 200 m, extended every 10 m,
// trimmed 100 m behind. Memory stays bounded and the road stays consistent.
TEST(RoadGrowth, TenKilometreDriveStaysBounded) {
  const auto points = test::winding_points(10'000.0, 9);
  const auto chord = test::chord_lengths(points);
  std::size_t seen = 0;
  const auto seen_until = [&](double s) {
    std::size_t last = seen;
    while (last < points.size() && chord[last] <= s) ++last;
    return last;
  };
  std::size_t first = seen_until(200.0);
  Road road = Road::from_polyline(slice(points, 0, first));
  seen = first;
  int largest = 0;
  const auto start = std::chrono::steady_clock::now();
  int steps = 0;  // timing printed only: debug and sanitizer builds are slow
  for (double car = 10.0; car + 200.0 < chord.back(); car += 10.0, ++steps) {
    const std::size_t last = seen_until(car + 200.0);
    road.extend(slice(points, seen, last));
    seen = last;
    road.trim_before(car - 100.0);
    largest = std::max(largest, road.stored_intervals());
  }
  const double per_step = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / steps;
  std::cout << "10 km drive: largest stored " << largest << " intervals (" << largest * road.options().knot_spacing
            << " m), " << per_step * 1e6 << " us per extend+trim\n";
  EXPECT_LT(largest * road.options().knot_spacing, 330.0);
  EXPECT_GT(road.start(), 9000.0);
  const std::size_t first_kept = seen_until(road.start() + 1.0);
  EXPECT_LT(test::worst_point_distance(road, slice(points, first_kept, seen), chord[first_kept]), 0.02);
}

// The settled road of a road fed piecewise stops refit_length before its end.
TEST(RoadGrowth, AGrowingRoadCountsItsLastStretchAsNotSettled) {
  std::vector<PathPoint> points;
  for (int i = 0; i <= 100; ++i) points.push_back(PathPoint{static_cast<double>(i), 0.0});
  Road road = Road::from_polyline(points);
  EXPECT_DOUBLE_EQ(road.settled_length(), road.length());
  road.set_open_end(true);
  EXPECT_DOUBLE_EQ(road.settled_length(), road.length() - road.options().refit_length);
}

}  // namespace
}  // namespace advroad
