// The route walk through internal lanes and the lane geometry -> curvature
// conversion, on lane shapes like SUMO's (unequal spacing, duplicates, corners).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fake_sumo.hpp"
#include "model/error.hpp"
#include "road/road.hpp"
#include "route_lanes.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
using sumo::Point;

namespace {

std::vector<Point> straight(Point from, Point to, double spacing) {
  const double length = std::hypot(to.x - from.x, to.y - from.y);
  const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  std::vector<Point> out;
  for (int i = 0; i <= n; ++i) out.push_back({from.x + (to.x - from.x) * i / n, from.y + (to.y - from.y) * i / n});
  return out;
}

// Counter-clockwise arc around (cx, cy) from angle a0 to a1, a point about every `spacing` metres.
std::vector<Point> arc(double cx, double cy, double r, double a0, double a1, double spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) * r / spacing)));
  std::vector<Point> out;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    out.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return out;
}

Road road_along(FakeSumo& sumo, const std::vector<std::string>& route) {
  sumo::RouteLanes lanes(sumo, route, 0);
  const auto points = lanes.read_until(1e9);
  return Road::from_polyline(points);
}

}  // namespace

TEST(RouteLanes, CircleLaneGivesItsCurvature) {
  for (double radius : {15.0, 25.0, 40.0, 200.0}) {
    FakeSumo sumo;
    // A lane sampled every ~1 m on a circle: 270 degrees, counter-clockwise.
    sumo.add_lane("ring", 0, arc(0, 0, radius, -std::numbers::pi / 2, std::numbers::pi, 1.0));
    const Road road = road_along(sumo, {"ring"});
    const double length = road.length();
    double worst = 0;
    for (double s = 10; s < length - 10; s += 0.5) worst = std::max(worst, std::abs(road.curvature(s).kappa * radius - 1.0));
    EXPECT_LT(worst, 0.02) << "R = " << radius;
  }
}

TEST(RouteLanes, WalksThroughSplitInternalLanesAndJoinsSmoothly) {
  FakeSumo sumo;
  sumo.add_lane("a", 0, straight({0, 0}, {100, 0}, 7.3));
  // A junction: two internal lanes, the second starting with a duplicate point and
  // one of only two identical points (as real networks have).
  sumo.add_lane(":j_0", 0, {{100, 0}, {101.5, 0.05}, {103, 0.2}});
  sumo.add_lane(":j_1", 0, {{103, 0.2}, {103, 0.2}});
  sumo.add_lane(":j_2", 0, {{103, 0.2}, {104.5, 0.4}, {106, 0.7}});
  // Then an arc of radius 30 m turning left (starting tangent to the junction exit).
  const double heading = std::atan2(0.3, 1.5);
  const double cx = 106 - 30 * std::sin(heading), cy = 0.7 + 30 * std::cos(heading);
  sumo.add_lane("b", 0, arc(cx, cy, 30, heading - std::numbers::pi / 2, heading, 1.0));
  sumo.link("a_0", "b_0", ":j_0_0");
  sumo.link(":j_0_0", "b_0", ":j_1_0");
  sumo.link(":j_1_0", "b_0", ":j_2_0");
  sumo.link(":j_2_0", "b_0");
  sumo::RouteLanes lanes(sumo, {"a", "b"}, 0);
  ASSERT_EQ(lanes.lanes().size(), 5u);
  EXPECT_EQ(lanes.lanes()[1].lane, ":j_0_0");
  EXPECT_EQ(lanes.lanes()[3].lane, ":j_2_0");
  EXPECT_NEAR(lanes.distance_to_edge("b"), 100 + sumo::polyline_length(sumo.lanes[":j_0_0"].shape) +
                                               sumo::polyline_length(sumo.lanes[":j_2_0"].shape), 1e-9);
  const Road road = Road::from_polyline(lanes.read_until(1e9));
  double max_kappa = 0, max_jump = 0, previous = road.curvature(0).kappa;
  for (double s = 0; s < road.length(); s += 0.1) {
    const CurvatureSample k = road.curvature(s);
    ASSERT_TRUE(std::isfinite(k.kappa) && std::isfinite(k.dkappa) && std::isfinite(k.ddkappa));
    max_kappa = std::max(max_kappa, std::abs(k.kappa));
    max_jump = std::max(max_jump, std::abs(k.kappa - previous));
    previous = k.kappa;
  }
  // Bounded (the corners at the junction are gentle) and smooth, and the arc keeps
  // its curvature: the peak is not underestimated.
  EXPECT_LT(max_kappa, 0.2);
  EXPECT_LT(max_jump, 0.01);
  EXPECT_NEAR(road.curvature(lanes.distance_to_edge("b") + 20).kappa, 1.0 / 30, 0.02 / 30);
}

TEST(RouteLanes, DegenerateLaneAloneIsAClearError) {
  FakeSumo sumo;
  sumo.add_lane("dot", 0, {{5, 5}, {5, 5}});
  sumo::RouteLanes lanes(sumo, {"dot"}, 0);
  EXPECT_THROW(Road::from_polyline(lanes.read_until(1e9)), InputError);
}

TEST(RouteLanes, UnknownEdgeAndDisconnectedRouteNameTheEdges) {
  FakeSumo sumo;
  sumo.add_lane("a", 0, straight({0, 0}, {50, 0}, 5));
  sumo.add_lane("b", 0, straight({50, 0}, {100, 0}, 5));
  try {
    sumo::RouteLanes(sumo, {"a", "zz"}, 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'zz' is not in the network"), std::string::npos) << e.what();
  }
  try {
    sumo::RouteLanes(sumo, {"a", "b"}, 0);  // no connection a -> b
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not connected"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sumo::RouteLanes(sumo, {"a"}, 3), InputError);
  EXPECT_THROW(sumo::RouteLanes(sumo, {}, 0), InputError);
}

TEST(RouteLanes, ReadsIncrementallyAndTheRoadGrows) {
  FakeSumo sumo;
  std::vector<std::string> route;
  for (int i = 0; i < 10; ++i) {
    const std::string e = "e" + std::to_string(i);
    sumo.add_lane(e, 0, straight({100.0 * i, 0}, {100.0 * (i + 1), 0}, 3.1), i < 5 ? 13.89 : 22.22);
    if (i > 0) sumo.link("e" + std::to_string(i - 1) + "_0", e + "_0");
    route.push_back(e);
  }
  sumo::RouteLanes lanes(sumo, route, 0);
  Road road = Road::from_polyline(lanes.read_until(250));
  EXPECT_NEAR(lanes.length_read(), 300, 1e-9);
  EXPECT_FALSE(lanes.finished());
  road.extend(lanes.read_until(1e9));
  EXPECT_TRUE(lanes.finished());
  EXPECT_NEAR(road.length(), 1000, 1e-6);
  EXPECT_DOUBLE_EQ(road.speed_limit(700), 22.22);
  EXPECT_DOUBLE_EQ(road.speed_limit(100), 13.89);
  EXPECT_DOUBLE_EQ(road.widths(500).left, 1.5);
  EXPECT_DOUBLE_EQ(lanes.max_speed(), 22.22);
}
