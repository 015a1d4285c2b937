// Lanes along the route (SPEC 8.3): the lane sequence from the connections, and the
// reference of a lane change within an edge (C^2 in d, the union of both lanes as
// its corridor, its length), on the fake SUMO.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

#include "fake_sumo.hpp"
#include "lane_change.hpp"
#include "lane_change_gate.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"
#include "road/road.hpp"
#include "route_lanes.hpp"
#include "traffic_rules.hpp"
#include "traffic_view.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
using advroad::testing::error_of;

namespace {

constexpr double kLaneGap = 3.0;  // the fake's lanes are 3 m wide


// Edge `edge` with `lanes` parallel straight lanes from x0 to x1 (lane i at y = 3 i).
void add_edge(FakeSumo& sumo, const std::string& edge, int lanes, double x0, double x1, double speed = 13.89) {
  for (int i = 0; i < lanes; ++i) sumo.add_lane(edge, i, {{x0, kLaneGap * i}, {x1, kLaneGap * i}}, speed);
}

std::vector<std::string> lane_ids(const sumo::RouteLanes& lanes) {
  std::vector<std::string> out;
  for (const sumo::LaneSpan& span : lanes.lanes()) out.push_back(span.lane);
  return out;
}

}  // namespace

TEST(LaneSequence, StaysInLaneWhereTheRouteGoesOn) {
  FakeSumo sumo;
  add_edge(sumo, "e", 2, 0, 200);
  add_edge(sumo, "f", 2, 200, 400);
  sumo.link("e_0", "f_0");
  sumo.link("e_1", "f_1");
  const sumo::RouteLanes lanes(sumo, {"e", "f"}, 1);
  EXPECT_EQ(lane_ids(lanes), (std::vector<std::string>{"e_1", "f_1"}));
  EXPECT_TRUE(lanes.lane_changes().empty());
}

TEST(LaneSequence, ChangesWithinTheEdgeWhereTheRouteNeedsIt) {
  // Only e_0 leads to the exit x, from e_2: one change over two lanes.
  FakeSumo sumo;
  add_edge(sumo, "e", 3, 0, 300, 25.0);
  add_edge(sumo, "f", 3, 300, 500, 25.0);
  sumo.add_lane("x", 0, {{300, -5}, {500, -40}});
  for (int i = 0; i < 3; ++i) sumo.link("e_" + std::to_string(i), "f_" + std::to_string(i));
  sumo.link("e_0", "x_0");
  const sumo::RouteLanes lanes(sumo, {"e", "x"}, 2);
  EXPECT_EQ(lane_ids(lanes), (std::vector<std::string>{"e_2", "e_0", "x_0"}));
  ASSERT_EQ(lanes.lane_changes().size(), 1u);
  const sumo::LaneChange& change = lanes.lane_changes()[0];
  EXPECT_EQ(change.from_lane, "e_2");
  EXPECT_EQ(change.to_lane, "e_0");
  EXPECT_EQ(change.next_edge, "x");
  // max(4 s x 25 m/s, 40 m) per lane crossed, 5 m after the edge's start.
  EXPECT_NEAR(change.start_s, 5.0, 1e-9);
  EXPECT_NEAR(change.end_s - change.start_s, 200.0, 1e-9);
  EXPECT_LE(change.end_s, 300.0 - 5.0);
}

TEST(LaneSequence, PrefersTheLaneTheRouteGoesOnFarthestFromThenTheRightmost) {
  FakeSumo sumo;
  add_edge(sumo, "e", 2, 0, 200);
  add_edge(sumo, "f", 3, 200, 400);
  add_edge(sumo, "g", 1, 400, 600);
  // e_0 fans out to f_0 and f_1; only f_1 and f_2 lead on to g.
  sumo.link("e_0", "f_0");
  sumo.link("e_0", "f_1");
  sumo.link("e_1", "f_2");
  sumo.link("f_1", "g_0");
  sumo.link("f_2", "g_0");
  EXPECT_EQ(lane_ids(sumo::RouteLanes(sumo, {"e", "f", "g"}, 0)), (std::vector<std::string>{"e_0", "f_1", "g_0"}));
  // Where both go on equally, the rightmost.
  EXPECT_EQ(lane_ids(sumo::RouteLanes(sumo, {"e", "f"}, 0)), (std::vector<std::string>{"e_0", "f_0"}));
  // A change where two lanes lead on equally far: the fewest lanes crossed.
  FakeSumo three;
  add_edge(three, "e", 3, 0, 200);
  three.add_lane("x", 0, {{200, 0}, {300, 0}});
  three.link("e_0", "x_0");
  three.link("e_1", "x_0");
  EXPECT_EQ(lane_ids(sumo::RouteLanes(three, {"e", "x"}, 2)), (std::vector<std::string>{"e_2", "e_1", "x_0"}));
}

TEST(LaneSequence, RefusesARouteNoLaneLeadsOnOrTooShortToChange) {
  FakeSumo sumo;
  add_edge(sumo, "e", 2, 0, 50);
  add_edge(sumo, "f", 2, 50, 150);
  sumo.add_lane("g", 0, {{150, 0}, {250, 0}});
  sumo.link("e_0", "f_0");
  sumo.link("f_1", "g_0");
  EXPECT_EQ(error_of([&] { sumo::RouteLanes(sumo, {"e", "g"}, 0); }),
            "ego route is not connected: no connection from lane 'e_0' (edge 'e') to edge 'g'");
  sumo.link("e_1", "f_1");
  sumo.link("e_1", "g_0");
  EXPECT_EQ(error_of([&] { sumo::RouteLanes(sumo, {"e", "g"}, 0); }),
            "edge 'e' is 50.0 m long, too short for the lane change from lane 'e_0' to lane 'e_1' (55.6 m and 5 m at either "
            "end)");
  EXPECT_EQ(sumo::RouteLanes(sumo, {"e", "f", "g"}, 0).lane_changes().at(0).edge, "f");
}

TEST(LaneSequence, AChangeNeededLaterIsMadeOnTheFirstEdgeWithRoomForIt) {
  // A long edge e, then f too short to change on, where only f_0 leads to the exit x
  // (as a motorway's last stretch before an exit): the change is made on e.
  FakeSumo sumo;
  add_edge(sumo, "e", 3, 0, 900, 27.8);
  add_edge(sumo, "f", 3, 900, 1000, 27.8);
  sumo.add_lane("x", 0, {{1000, -3}, {1100, -30}});
  for (int i = 0; i < 3; ++i) sumo.link("e_" + std::to_string(i), "f_" + std::to_string(i));
  sumo.link("f_0", "x_0");
  const sumo::RouteLanes lanes(sumo, {"e", "f", "x"}, 2);
  EXPECT_EQ(lane_ids(lanes), (std::vector<std::string>{"e_2", "e_0", "f_0", "x_0"}));
  ASSERT_EQ(lanes.lane_changes().size(), 1u);
  EXPECT_EQ(lanes.lane_changes()[0].edge, "e");
  EXPECT_NEAR(lanes.lane_changes()[0].end_s - lanes.lane_changes()[0].start_s, 2 * 4.0 * 27.8, 1e-9);
  // Where the route stays on e and f, the ego stays in its lane.
  EXPECT_TRUE(sumo::RouteLanes(sumo, {"e", "f"}, 2).lane_changes().empty());
}

TEST(LaneChangePath, OffsetIsTheQuinticSmoothstepAndTheCorridorTheUnionOfBothLanes) {
  FakeSumo sumo;
  add_edge(sumo, "e", 2, 0, 300, 20.0);
  sumo.add_lane("x", 0, {{300, kLaneGap}, {400, kLaneGap}}, 20.0);
  sumo.link("e_1", "x_0");
  sumo::RouteLanes lanes(sumo, {"e", "x"}, 0);
  const sumo::LaneChange change = lanes.lane_changes().at(0);
  const double length = change.end_s - change.start_s;
  EXPECT_NEAR(length, 80.0, 1e-9);  // 4 s at 20 m/s
  const std::vector<PathPoint> points = lanes.read_until(1e9);
  int inside = 0;
  for (const PathPoint& p : points) {
    const double t = (p.x - change.start_s) / length;
    EXPECT_NEAR(p.y, kLaneGap * sumo::smoothstep5(t), 1e-9) << "x = " << p.x;
    if (t >= 0 && t < 1 - 1e-12) {  // widths hold from a point on: the change's first point has the union
      ++inside;
      EXPECT_NEAR(p.y + p.widths.left, kLaneGap + 1.5, 1e-9);  // the left lane's left edge
      EXPECT_NEAR(p.y - p.widths.right, -1.5, 1e-9);           // the right lane's right edge
    } else {
      EXPECT_NEAR(p.widths.left, 1.5, 1e-9);
      EXPECT_NEAR(p.widths.right, 1.5, 1e-9);
    }
  }
  EXPECT_GE(inside, 60);
  // The road fitted to it: its curvature is continuous (C^2 in d) and peaks at d''.
  const Road road = Road::from_polyline(points);
  const double peak = kLaneGap * 10.0 / std::sqrt(3.0) / (length * length);  // max |w''| = 10 / sqrt(3)
  double worst = 0.0, largest_jump = 0.0, previous = road.curvature(1.0).kappa;
  for (double s = 1.1; s < road.length() - 1.0; s += 0.1) {
    const double kappa = road.curvature(s).kappa;
    worst = std::max(worst, std::abs(kappa));
    largest_jump = std::max(largest_jump, std::abs(kappa - previous));
    previous = kappa;
  }
  EXPECT_NEAR(worst, peak, 0.1 * peak);
  EXPECT_LT(largest_jump, 0.02 * peak);
}

TEST(LaneChangePath, SmoothstepIsC2WithFlatEnds) {
  EXPECT_DOUBLE_EQ(sumo::smoothstep5(0.0), 0.0);
  EXPECT_DOUBLE_EQ(sumo::smoothstep5(1.0), 1.0);
  for (double t : {0.0, 1.0}) {
    EXPECT_DOUBLE_EQ(sumo::smoothstep5_d1(t), 0.0);
    EXPECT_DOUBLE_EQ(sumo::smoothstep5_d2(t), 0.0);
  }
  const double h = 1e-5;
  for (double t = 0.05; t < 1.0; t += 0.1) {
    EXPECT_NEAR((sumo::smoothstep5(t + h) - sumo::smoothstep5(t - h)) / (2 * h), sumo::smoothstep5_d1(t), 1e-6);
    EXPECT_NEAR((sumo::smoothstep5_d1(t + h) - sumo::smoothstep5_d1(t - h)) / (2 * h), sumo::smoothstep5_d2(t), 1e-5);
  }
}

TEST(LaneChangePath, OptionsBelowTwoSecondsAreRefused) {
  FakeSumo sumo;
  add_edge(sumo, "e", 1, 0, 100);
  EXPECT_EQ(error_of([&] { sumo::RouteLanes(sumo, {"e"}, 0, "", {.duration_s = 1.0}); }),
            "lane change duration 1 s must be at least 2 s");
}

// The gap rule before a change (lane_change_gate.hpp): d (50 m, 2 lanes) is too
// short to change on, so the change from e_0 to e_1 (for x) starts 5 m into e, at
// s = 55; followers come on e_1 or on d_1, which leads into it.
class LaneChangeGateTest : public ::testing::Test {
 protected:
  LaneChangeGateTest() {
    add_edge(sumo, "d", 2, 0, 50);
    add_edge(sumo, "e", 2, 50, 350);
    sumo.add_lane("x", 0, {{350, 3}, {450, 3}});
    sumo.link("d_0", "e_0");
    sumo.link("d_1", "e_1");
    sumo.link("e_1", "x_0");
  }
  std::optional<double> hold(double rear_s, double speed) {
    sumo::RouteLanes lanes(sumo, {"d", "e", "x"}, 0);
    EXPECT_EQ(lanes.lane_changes().at(0).edge, "e");
    EXPECT_NEAR(lanes.lane_changes().at(0).start_s, 55.0, 1e-9);
    TrafficView view(sumo, lanes, "ego");
    LaneChangeGate gate(sumo, lanes, view, "ego");
    return gate.hold_s(traffic, car, rear_s, speed);
  }
  FakeSumo sumo;
  Scenario::Traffic traffic;  // comfort 3 m/s^2, g_0 3 m
  const VehicleParams car = load_vehicle(default_vehicle_file());
};

TEST_F(LaneChangeGateTest, AnEmptyTargetLaneLetsTheChangeGo) { EXPECT_FALSE(hold(20.0, 5.0)); }

TEST_F(LaneChangeGateTest, ACarAlongsideHoldsTheEgoBeforeTheChangesStart) {
  sumo.place("side", "d_1", 20.0 + car.rear_to_centre, 5.0);  // front bumper level with the ego's centre
  const std::optional<double> stop = hold(20.0, 5.0);
  ASSERT_TRUE(stop);
  EXPECT_NEAR(*stop, 55.0 - kStopLineMarginM - front_overhang(car), 1e-9);
  // Too fast to stop comfortably before the start: the change goes ahead.
  EXPECT_FALSE(hold(20.0, 14.0));
}

TEST_F(LaneChangeGateTest, AFollowerMustBeItsOwnStoppingDistanceBehind) {
  const double back = 20.0 + car.rear_to_centre - car.half_length();
  sumo.place("follower", "d_1", back - 14.0, 10.0);  // needs 10^2 / (2 4.5) + 3 = 14.1 m
  EXPECT_TRUE(hold(20.0, 5.0));
  sumo.vehicles["follower"].speed = 9.0;  // needs 12.0 m
  EXPECT_FALSE(hold(20.0, 5.0));
}

TEST_F(LaneChangeGateTest, ALeaderOnTheTargetLaneMustLeaveRoomToStopBehindItsWorstCase) {
  // At 12 m/s the ego needs 24 m at 3 m/s^2; a stopped car on e_1 with its rear at
  // s = 47.5 + 4.52 leaves 52.02 - 3 - front.
  const double front = 20.0 + front_overhang(car);
  sumo.place("ahead", "e_1", front + 3.0 + 24.0 + 4.52 + 1.0 - 50.0, 0.0);
  EXPECT_FALSE(hold(20.0, 12.0));
  sumo.vehicles.clear();
  sumo.place("ahead", "e_1", front + 3.0 + 24.0 + 4.52 - 1.0 - 50.0, 0.0);
  EXPECT_TRUE(hold(20.0, 12.0));
}
