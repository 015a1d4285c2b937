// Where a route's reference bends tighter than the car steers (plugin/tight_bend.hpp),
// on a fake network: a straight, a quarter circle of radius R, a straight.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fake_sumo.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"
#include "road_feed.hpp"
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

// SPEC 8.4, junctions: an internal lane that turns late and tight (radius 3 m) in a
// junction whose outline leaves room for a wider turn, and a U-turn in a junction
// too small for one.
namespace {

// Lane a (50 m east to (50, 0)), the internal lane ":J_0_0" of junction J, lane c on
// from its end, away along `out` (a unit vector).
void junction_turn(FakeSumo& sumo, const std::vector<Point>& internal, Point out, const std::vector<Point>& outline) {
  std::vector<Point> a, c;
  for (int i = 0; i <= 50; ++i) a.push_back({double(i), 0.0});
  for (int i = 0; i <= 50; ++i) c.push_back({internal.back().x + out.x * i, internal.back().y + out.y * i});
  sumo.add_lane("a", 0, a);
  sumo.add_lane(":J_0", 0, internal);
  sumo.add_lane("c", 0, c);
  sumo.link("a_0", "c_0", ":J_0_0");
  sumo.link(":J_0_0", "c_0");
  sumo.junctions["J"] = outline;
}

// 8 m straight into the junction, a left quarter circle of radius 3 m, 5 m north, in
// a 17 m x 14 m junction.
void late_tight_turn(FakeSumo& sumo) {
  std::vector<Point> internal;
  for (int i = 0; i <= 8; ++i) internal.push_back({50.0 + i, 0.0});
  for (int i = 1; i <= 24; ++i) {  // 3.75 degrees a vertex: no kink
    const double a = -std::numbers::pi / 2 + std::numbers::pi / 2 * i / 24;
    internal.push_back({58.0 + 3.0 * std::cos(a), 3.0 + 3.0 * std::sin(a)});
  }
  for (int i = 1; i <= 5; ++i) internal.push_back({61.0, 3.0 + i});
  junction_turn(sumo, internal, {0.0, 1.0}, {{50, -6}, {67, -6}, {67, 8}, {50, 8}});
}

// A U-turn of radius 1.5 m into lane c 3 m to the left, going west, in a 5 m x 7 m
// junction.
void tight_u_turn(FakeSumo& sumo) {
  std::vector<Point> internal;
  for (int i = 0; i <= 16; ++i) {
    const double a = -std::numbers::pi / 2 + std::numbers::pi * i / 16;
    internal.push_back({50.0 + 1.5 * std::cos(a), 1.5 + 1.5 * std::sin(a)});
  }
  junction_turn(sumo, internal, {-1.0, 0.0}, {{50, -2}, {55, -2}, {55, 5}, {50, 5}});
}

Scenario junction_scenario(std::vector<std::string> route) {
  Scenario sc;
  sc.file = "junction.yaml";
  sc.sumo.net = "junction.net.xml";
  sc.ego.route = std::move(route);
  sc.ego.vehicle_file = default_vehicle_file();
  return sc;
}

}  // namespace

TEST(TightJunction, ItsOutlineMakesALateTightTurnDrivable) {
  FakeSumo sumo;
  late_tight_turn(sumo);
  sumo::RouteLanes lanes(sumo, {"a", "c"}, 0);
  lanes.use_band({.e_max = 0.5, .car_width = 1.817});
  const std::vector<TightBend> before = bends_beyond(lanes, kSteerable, 1e9);
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(before[0].lane, ":J_0_0");
  EXPECT_EQ(sumo::junction_of_lane(before[0].lane), "J");

  lanes.use_band({.e_max = 0.5, .car_width = 1.817}, {"J"}, 1.5);
  EXPECT_TRUE(bends_beyond(lanes, kSteerable, 1e9).empty());
  // Inside the junction the bounds reach to its outline; far from it they are the lane's.
  sumo::RouteLanes copy = lanes;
  double widest = 0.0;
  for (const PathPoint& p : copy.read_until(1e9)) {
    if (p.x < 20.0) {
      EXPECT_DOUBLE_EQ(p.widths.left + p.widths.right, 3.0);
    }
    if (p.x > 50.5 && p.x < 66.5 && p.y > -5.5 && p.y < 7.5) widest = std::max(widest, p.widths.left + p.widths.right);
  }
  EXPECT_GT(widest, 6.0);

  // Through the RoadFeed: accepted, and the lanes it reads are the widened ones.
  const VehicleParams car = load_vehicle(default_vehicle_file());
  const Scenario sc = junction_scenario({"a", "c"});
  const RoadFeed feed(sumo, sc, EgoVehicle{"", "", sc.ego.route}, car, MpcConfig{});
  EXPECT_TRUE(bends_beyond(feed.lanes(), kSteerable, 1e9).empty());
}

TEST(TightJunction, ATurnTooTightForItsOutlineIsRefusedNamingTheJunction) {
  FakeSumo sumo;
  tight_u_turn(sumo);
  const VehicleParams car = load_vehicle(default_vehicle_file());
  const Scenario sc = junction_scenario({"a", "c"});
  try {
    const RoadFeed feed(sumo, sc, EgoVehicle{"", "", sc.ego.route}, car, MpcConfig{});
    FAIL() << "the route was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("junction.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("junction 'J'"), std::string::npos) << message;
    EXPECT_NE(message.find("':J_0_0'"), std::string::npos) << message;
    EXPECT_NE(message.find("1/m"), std::string::npos) << message;
  }
  // Also with the junction's band off.
  Scenario off = sc;
  off.road.junction_e_max_m = 0.0;
  EXPECT_THROW(RoadFeed feed(sumo, off, EgoVehicle{"", "", off.ego.route}, car, MpcConfig{}), InputError);
}

TEST(TightJunction, InternalLaneNamesItsJunction) {
  EXPECT_EQ(sumo::junction_of_lane(":J_0_0"), "J");
  EXPECT_EQ(sumo::junction_of_lane(":cluster_1_2_12_1"), "cluster_1_2");
  EXPECT_EQ(sumo::junction_of_lane("165986119#3_0"), "");
}
