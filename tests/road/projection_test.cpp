// Frenet geometry: pose, to_global and project agree; project picks the branch
// the hint is on; heading of the geometry agrees with kappa.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "road/road.hpp"
#include "road_test_support.hpp"

namespace advroad {
namespace {

constexpr double kPi = std::numbers::pi;

Road winding_road() {
  const std::vector<RoadPiece> pieces = {RoadPiece::straight(30, 10), RoadPiece::arc(40, 1.0 / 20.0, 10),
                                         RoadPiece::clothoid(20, 0.05, -0.06, 10), RoadPiece::arc(30, -0.06, 10),
                                         RoadPiece::straight(30, 10)};
  return Road::from_pieces({-300.0, 4000.0, 2.0}, pieces);
}

void expect_round_trip(const Road& road, double max_offset, const char* name) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> along(0.0, road.length()), offset(-max_offset, max_offset),
      heading(-0.5, 0.5), hint_error(-3.0, 3.0);
  double worst_s = 0.0, worst_d = 0.0, worst_mu = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double s = along(random), d = offset(random), mu = heading(random);
    const Pose2 global = road.to_global(s, d, mu);
    const FrenetPose back = road.project(global.x, global.y, global.heading, s + hint_error(random));
    worst_s = std::max(worst_s, std::abs(back.s - s));
    worst_d = std::max(worst_d, std::abs(back.d - d));
    worst_mu = std::max(worst_mu, std::abs(back.mu - mu));
  }
  std::cout << name << " round trip: worst |ds| " << worst_s << ", |dd| " << worst_d << ", |dmu| " << worst_mu << "\n";
  EXPECT_LT(worst_s, 1e-6);
  EXPECT_LT(worst_d, 1e-6);
  EXPECT_LT(worst_mu, 1e-9);
}

TEST(Projection, RoundTripOnCurvedRoads) {
  expect_round_trip(winding_road(), 2.0, "winding pieces road");
  expect_round_trip(Road::from_polyline(test::circle_points(15.0, 80.0, 1.0, 500.0, -700.0)), 2.0, "R = 15 polyline");
  std::vector<PathPoint> corner;
  for (double s = 0.0; s <= 40.0; s += 1.0) corner.push_back({s, 0.0, 10, {}});
  for (double s = 1.0; s <= 40.0; s += 1.0) corner.push_back({40.0 + s * std::cos(0.5), s * std::sin(0.5), 10, {}});
  expect_round_trip(Road::from_polyline(corner), 1.5, "corner polyline");
}

// A point on the path projects onto itself with d = 0, mu = yaw - heading.
TEST(Projection, PoseAndToGlobalAgree) {
  const Road road = winding_road();
  for (double s = 0.0; s <= road.length(); s += 3.7) {
    const Pose2 on = road.pose(s);
    const Pose2 global = road.to_global(s, 0.0, 0.25);
    EXPECT_DOUBLE_EQ(global.x, on.x);
    EXPECT_DOUBLE_EQ(global.y, on.y);
    EXPECT_NEAR(global.heading, wrap_angle(on.heading + 0.25), 1e-15);
    const Pose2 left = road.to_global(s, 1.0, 0.0);  // d > 0 is to the left
    EXPECT_NEAR(left.x - on.x, -std::sin(on.heading), 1e-12);
    EXPECT_NEAR(left.y - on.y, std::cos(on.heading), 1e-12);
  }
}

TEST(Projection, MuIsWrapped) {
  const Road road = winding_road();
  const Pose2 on = road.pose(50.0);
  EXPECT_NEAR(road.project(on.x, on.y, on.heading + 3.0, 50.0).mu, 3.0, 1e-12);
  EXPECT_NEAR(road.project(on.x, on.y, on.heading + kPi + 0.1, 50.0).mu, -kPi + 0.1, 1e-12);
  EXPECT_NEAR(road.project(on.x, on.y, on.heading - 8.0 * kPi + 0.2, 50.0).mu, 0.2, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-15);
}

// Hairpin: straight, 180 degrees at R = 4 m, straight back 8 m beside the first.
// A point 4.5 m left of the first leg is 3.5 m from the second: the hint decides.
TEST(Projection, HairpinPicksTheHintedBranch) {
  const std::vector<RoadPiece> pieces = {RoadPiece::straight(40, 10), RoadPiece::arc(4.0 * kPi, 0.25, 10),
                                         RoadPiece::straight(40, 10)};
  const Road road = Road::from_pieces({0, 0, 0}, pieces);
  const double back_leg_s = 40.0 + 4.0 * kPi + 20.0;  // x = 20 on the way back
  // The C2 blends into and out of the tight arc widen the hairpin a little.
  const double back_leg_y = road.pose(back_leg_s).y;
  ASSERT_NEAR(back_leg_y, 8.0, 0.2);
  const FrenetPose on_first = road.project(20.0, 4.5, 0.0, 19.0);
  EXPECT_NEAR(on_first.s, 20.0, 0.01);
  EXPECT_NEAR(on_first.d, 4.5, 0.01);
  const FrenetPose on_second = road.project(20.0, 4.5, kPi, back_leg_s + 1.0);
  EXPECT_NEAR(on_second.s, back_leg_s, 0.02);
  EXPECT_NEAR(on_second.d, back_leg_y - 4.5, 0.01);
  EXPECT_NEAR(on_second.mu, 0.0, 1e-3);
  // A hint on the wrong leg far from the car: the foot found from it is 8 m
  // away, beyond the capture distance, so the global search finds the near leg.
  const FrenetPose recovered = road.project(5.0, 8.3, kPi, 0.0);
  EXPECT_NEAR(recovered.s, 40.0 + 4.0 * kPi + 35.0, 0.02);
  EXPECT_NEAR(recovered.d, back_leg_y - 8.3, 0.01);
  // A hint that is not a number falls back to the start and then searches.
  EXPECT_NEAR(road.project(5.0, 8.3, kPi, NAN).s, recovered.s, 1e-9);
}

// Beyond the ends the path continues on the end arc: still a round trip.
TEST(Projection, BeyondTheEnds) {
  const Road road = winding_road();
  for (const double s : {-10.0, -0.5, road.length() + 0.5, road.length() + 10.0}) {
    const Pose2 global = road.to_global(s, 0.7, 0.1);
    const FrenetPose back = road.project(global.x, global.y, global.heading, std::clamp(s, 0.0, road.length()));
    EXPECT_NEAR(back.s, s, 1e-6);
    EXPECT_NEAR(back.d, 0.7, 1e-6);
  }
  // Pose is continuous across the end.
  const Pose2 a = road.pose(road.length() - 1e-7), b = road.pose(road.length() + 1e-7);
  EXPECT_NEAR(a.x, b.x, 1e-6);
  EXPECT_NEAR(a.heading, b.heading, 1e-6);
}

TEST(Projection, FastWithAGoodHint) {
  const Road road = Road::from_polyline(test::circle_points(300.0, 5000.0, 2.0));
  std::vector<Pose2> cars;
  for (double s = 10.0; s < road.length() - 10.0; s += 1.0) cars.push_back(road.to_global(s, 0.8, 0.05));
  const auto start = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (std::size_t i = 0; i < cars.size(); ++i) sink += road.project(cars[i].x, cars[i].y, cars[i].heading, 10.0 + i + 0.3).s;
  const double per_call =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / static_cast<double>(cars.size());
  std::cout << "project(): " << per_call * 1e9 << " ns per call (" << sink << ")\n";
#ifdef NDEBUG  // timings mean nothing in debug or sanitizer builds
  EXPECT_LT(per_call, 2e-5);
#endif
}

}  // namespace
}  // namespace advroad
