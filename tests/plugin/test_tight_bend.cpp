// Where a route's reference bends tighter than the car steers (plugin/tight_bend.hpp),
// on a fake network: a straight, a quarter circle of radius R, a straight.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fake_sumo.hpp"
#include "route_lanes.hpp"
#include "tight_bend.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
using sumo::Point;

namespace {

constexpr double kSteerable = 0.255;  // [1/m] tan(0.6) / 2.68, config/vehicle.yaml's car

// Lanes a (50 m east), b (a left quarter circle of radius r) and c (50 m north).
void quarter_turn(FakeSumo& sumo, double r) {
  std::vector<Point> a, b, c;
  for (int i = 0; i <= 50; ++i) a.push_back({double(i), 0.0});
  const int n = std::max(4, static_cast<int>(std::ceil(r * std::numbers::pi / 2 / 0.5)));
  for (int i = 0; i <= n; ++i) {
    const double angle = -std::numbers::pi / 2 + std::numbers::pi / 2 * i / n;
    b.push_back({50.0 + r * std::cos(angle), r + r * std::sin(angle)});
  }
  for (int i = 0; i <= 50; ++i) c.push_back({50.0 + r, r + i});
  sumo.add_lane("a", 0, a);
  sumo.add_lane("b", 0, b);
  sumo.add_lane("c", 0, c);
  sumo.link("a_0", "b_0");
  sumo.link("b_0", "c_0");
}

}  // namespace

TEST(TightBend, NamesTheLaneAndCurvatureOfABendTighterThanTheCarSteers) {
  FakeSumo sumo;
  quarter_turn(sumo, 3.0);
  const sumo::RouteLanes lanes(sumo, {"a", "b", "c"}, 0);
  const std::optional<TightBend> bend = tightest_bend(lanes, kSteerable, 1e9);
  ASSERT_TRUE(bend.has_value());
  EXPECT_EQ(bend->lane, "b_0");
  EXPECT_GT(bend->kappa, kSteerable);  // a left turn: positive
  EXPECT_NEAR(bend->kappa, 1.0 / 3.0, 0.1);
  EXPECT_GT(bend->s, 50.0);
  EXPECT_LT(bend->s, 50.0 + 3.0 * std::numbers::pi / 2);
  EXPECT_NEAR(bend->lane_pos, bend->s - 50.0, 1e-6);
  // The copy was read, not the route itself.
  sumo::RouteLanes again = lanes;
  EXPECT_GT(again.read_until(1e9).size(), 100u);
}

TEST(TightBend, NoneForABendTheCarCanSteerOrOneBeyondTheEnd) {
  FakeSumo wide;
  quarter_turn(wide, 10.0);
  EXPECT_FALSE(tightest_bend(sumo::RouteLanes(wide, {"a", "b", "c"}, 0), kSteerable, 1e9).has_value());
  FakeSumo tight;
  quarter_turn(tight, 3.0);
  EXPECT_FALSE(tightest_bend(sumo::RouteLanes(tight, {"a", "b", "c"}, 0), kSteerable, 40.0).has_value());
}
