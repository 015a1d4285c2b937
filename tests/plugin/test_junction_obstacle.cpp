// A vehicle inside a junction on another connection's internal lane, standing in the
// ego's path (junction_obstacle.hpp): which lanes are looked at, when a footprint
// blocks the path, and the leader TrafficView then reports.
#include <gtest/gtest.h>

#include <numbers>

#include "fake_sumo.hpp"
#include "junction_obstacle.hpp"
#include "route_lanes.hpp"
#include "traffic_view.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
using advroad::testing::road_of;

namespace {

// Along x: edge a (60 m), the straight internal lane :j_0_0 (10 m), edge b. From a
// also a left turn: :j_1_0 (bending off to y = 2 at its end, where a turning car
// waits), continued by :j_2_0 to edge c; and :k_0_0, another approach's lane across.
FakeSumo turning_network() {
  FakeSumo sumo;
  sumo.add_lane("a", 0, {{0, 0}, {30, 0}, {60, 0}});
  sumo.add_lane(":j_0", 0, {{60, 0}, {70, 0}});
  sumo.add_lane("b", 0, {{70, 0}, {110, 0}, {150, 0}});
  sumo.add_lane(":j_1", 0, {{60, 0}, {64, 0.6}, {66, 2}});
  sumo.add_lane(":j_2", 0, {{66, 2}, {68, 6}, {68, 12}});
  sumo.add_lane("c", 0, {{68, 12}, {68, 60}});
  sumo.add_lane(":k_0", 0, {{65, -10}, {65, 10}});
  sumo.link("a_0", "b_0", ":j_0_0");
  sumo.link("a_0", "c_0", ":j_1_0", 'm');
  sumo.link(":j_0_0", "b_0");
  sumo.link(":j_1_0", "c_0", ":j_2_0", 'm');
  sumo.link(":j_2_0", "c_0");
  sumo.lanes.at(":j_0_0").internal_foes = {":k_0_0"};
  return sumo;
}

TEST(JunctionObstacle, LooksAtTheOtherConnectionsFromTheApproachLaneAndTheCrossingLanes) {
  FakeSumo sumo = turning_network();
  sumo::RouteLanes lanes(sumo, {"a", "b"}, 0);
  EXPECT_EQ(junction_neighbour_lanes(sumo, lanes, "a_0", ":j_0_0"),
            (std::vector<std::string>{":j_1_0", ":j_2_0", ":k_0_0"}));
}

TEST(JunctionObstacle, AFootprintBlocksThePathWhereItComesWithinTheBand) {
  FakeSumo sumo = turning_network();
  sumo::RouteLanes lanes(sumo, {"a", "b"}, 0);
  const Road road = road_of(lanes);
  const double band = 0.9 + kJunctionBandMarginM;
  // Beside the path, its right side 0.3 m outside the band: clear.
  EXPECT_FALSE(footprint_on_path(road, {{66, 2.4}, 0.0, 4.5, 1.8}, band, 65.0));
  // Its right side 0.1 m inside the band, from its rear at x = 61.5 to its front.
  const std::optional<PathBlock> beside = footprint_on_path(road, {{66, 2.0}, 0.0, 4.5, 1.8}, band, 65.0);
  ASSERT_TRUE(beside);
  EXPECT_NEAR(beside->begin_s, 61.5, 1e-6);
  EXPECT_NEAR(beside->end_s, 66.0, 1e-6);
  EXPECT_NEAR(beside->heading_cos, 1.0, 1e-9);
  // Across the path (heading -y), its front 2 m past the centre line: blocks where its
  // side faces the ego, moving across (no speed along the path).
  const std::optional<PathBlock> across = footprint_on_path(road, {{65, -2}, -std::numbers::pi / 2, 4.5, 1.8}, band, 65.0);
  ASSERT_TRUE(across);
  EXPECT_NEAR(across->begin_s, 64.1, 1e-6);
  EXPECT_NEAR(across->end_s, 65.9, 1e-6);
  EXPECT_NEAR(across->heading_cos, 0.0, 1e-9);
}

TEST(JunctionObstacle, ACarWaitingToTurnInsideTheJunctionIsTheLeader) {
  FakeSumo sumo = turning_network();
  sumo::RouteLanes lanes(sumo, {"a", "b"}, 0);
  const Road road = road_of(lanes);
  sumo.place("ego", "a_0", 40.0, 8.0);
  sumo.place("far", "b_0", 30.0, 5.0);
  // At the end of the left turn's first piece (x = 66, y = 2), heading up-left: its
  // rear reaches over the straight lane.
  sumo.place("turning", ":j_1_0", 100.0, 0.0);
  sumo.place("gone", ":j_2_0", 100.0, 3.0);  // on its way out of the junction, clear of the path
  TrafficView view(sumo, lanes, "ego");
  const TrafficSnapshot seen = view.observe(road, 40.0, 200.0);
  ASSERT_TRUE(seen.leader);
  EXPECT_EQ(seen.leader->id, "turning");
  EXPECT_GT(seen.leader->rear_s, 60.0);
  EXPECT_LT(seen.leader->rear_s, 66.0);
  EXPECT_DOUBLE_EQ(seen.leader->speed, 0.0);
  EXPECT_DOUBLE_EQ(seen.leader->emergency_decel, 9.0);
  // Once it has gone (placed beyond the path), the car on b is the leader again.
  sumo.place("turning", ":j_2_0", 100.0, 3.0);
  const TrafficSnapshot later = view.observe(road, 40.0, 200.0);
  ASSERT_TRUE(later.leader);
  EXPECT_EQ(later.leader->id, "far");
}

}  // namespace
