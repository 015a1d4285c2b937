// The internal lanes moveToXY does not search (hidden_internal_lanes.hpp) on a
// junction laid out as Bologna's junction 1: both lanes of the incoming edge cross
// it through a split internal lane, and only the first lane's chain is searched.
// EgoBridge places the ego on the other chain's second lane with moveTo, a step's
// travel short of the plant's front, and everywhere else with moveToXY.
#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ego_bridge.hpp"
#include "fake_sumo.hpp"
#include "hidden_internal_lanes.hpp"
#include "model/vehicle.hpp"
#include "route_lanes.hpp"
#include "sim/plant.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;

namespace {

constexpr double kStep = 0.05;  // [s]

// Along x: edge `in` (2 lanes, y = 0 and 3.2) to x = 50, a junction of split internal
// lanes (:j_0_k to x = 53, then :j_1_0 after :j_0_0 and :j_2_0 after :j_0_1, to
// x = 56), edge `out` (2 lanes) to x = 100.
FakeSumo split_junction() {
  FakeSumo sumo;
  for (int k = 0; k < 2; ++k) {
    const double y = 3.2 * k;
    sumo.add_lane("in", k, {{0, y}, {50, y}});
    sumo.add_lane(":j_0", k, {{50, y}, {53, y}});
    sumo.add_lane(":j_" + std::to_string(k + 1), 0, {{53, y}, {56, y}});
    sumo.add_lane("out", k, {{56, y}, {100, y}});
    const std::string second = ":j_" + std::to_string(k + 1) + "_0";
    sumo.link(sumo::lane_id("in", k), sumo::lane_id("out", k), sumo::lane_id(":j_0", k));
    sumo.link(sumo::lane_id(":j_0", k), sumo::lane_id("out", k), second);
    sumo.link(second, sumo::lane_id("out", k));
  }
  return sumo;
}

// The plant heading along +x at `speed` with its front bumper at (x, y).
Plant plant_with_front_at(double x, double y, double speed, const VehicleParams& car) {
  const PlantParams params;
  return Plant(params, Plant::state_from_centre_pose({x - 0.5 * car.length, y, 0.0}, speed, params));
}

class SplitJunction : public ::testing::Test {
 protected:
  // The ego inserted on lane `lane` of `in`, SUMO's driver off.
  void insert_on(int lane) {
    ego_.lane = lane;
    lanes_.emplace(sumo_, std::vector<std::string>{"in", "out"}, lane, "passenger");
    bridge_.emplace(sumo_, ego_, EgoVehicle{"DEFAULT_VEHTYPE", "passenger", {"in", "out"}}, car_);
    bridge_->insert("split.yaml");
  }
  FakeSumo sumo_ = split_junction();
  Scenario::Ego ego_;
  VehicleParams car_ = load_vehicle(default_vehicle_file());
  std::optional<sumo::RouteLanes> lanes_;
  std::optional<EgoBridge> bridge_;
};

}  // namespace

TEST(HiddenInternalLanes, OnlyTheSecondLaneOfTheChainNotStartingOnTheFirstLane) {
  FakeSumo sumo = split_junction();
  sumo::RouteLanes left(sumo, {"in", "out"}, 1);
  EXPECT_EQ(sumo::internal_lanes_hidden_from_xy(sumo, left.lanes()), std::set<std::string>{":j_2_0"});
  sumo::RouteLanes right(sumo, {"in", "out"}, 0);
  EXPECT_TRUE(sumo::internal_lanes_hidden_from_xy(sumo, right.lanes()).empty());
}

TEST(HiddenInternalLanes, ThePermissionsPlayNoPart) {
  FakeSumo sumo = split_junction();
  // The right chain's second lane closed to cars: moveToXY still searches that chain.
  sumo.lanes.at(":j_1_0").allowed = {"bus"};
  sumo::RouteLanes left(sumo, {"in", "out"}, 1, "passenger");
  EXPECT_EQ(sumo::internal_lanes_hidden_from_xy(sumo, left.lanes()), std::set<std::string>{":j_2_0"});
}

TEST(HiddenInternalLanes, FootInsideAShapeOnly) {
  const std::vector<sumo::Point> shape{{0, 0}, {3, 0}, {3, 4}};
  const std::optional<sumo::ShapeFoot> foot = sumo::foot_inside(shape, {3.5, 1});
  ASSERT_TRUE(foot);
  EXPECT_DOUBLE_EQ(foot->along, 4.0);
  EXPECT_DOUBLE_EQ(foot->distance, 0.5);
  EXPECT_FALSE(sumo::foot_inside(shape, {-1, 0.5}));  // before the start
  EXPECT_FALSE(sumo::foot_inside(shape, {3, 5}));     // beyond the end
}

TEST_F(SplitJunction, TheHiddenLaneIsReachedWithMoveToAStepShortOfThePlant) {
  insert_on(1);
  const double speed = 4.0, travel = speed * kStep;
  // On the hidden lane :j_2_0, 1.5 m into it.
  bridge_->push(plant_with_front_at(54.5, 3.2, speed, car_), *lanes_, kStep);
  ASSERT_EQ(sumo_.move_tos.size(), 1u);
  EXPECT_EQ(sumo_.move_tos[0].first, ":j_2_0");
  EXPECT_NEAR(sumo_.move_tos[0].second, 1.5 - travel, 1e-9);
  EXPECT_EQ(sumo_.moves, 0);
  EXPECT_DOUBLE_EQ(sumo_.vehicle_speed("ego"), speed);
  // SUMO's driver takes it on through the step to where the plant is.
  sumo_.step();
  EXPECT_NEAR(sumo_.vehicle_front("ego").x, 54.5, 1e-9);
  EXPECT_EQ(sumo_.vehicle_lane("ego"), ":j_2_0");
}

TEST_F(SplitJunction, AStepStartingOnTheLaneBeforeStartsThere) {
  insert_on(1);
  bridge_->push(plant_with_front_at(53.1, 3.2, 4.0, car_), *lanes_, kStep);  // 0.1 m in, 0.2 m of travel
  ASSERT_EQ(sumo_.move_tos.size(), 1u);
  EXPECT_EQ(sumo_.move_tos[0].first, ":j_0_1");
  EXPECT_NEAR(sumo_.move_tos[0].second, 3.0 - 0.1, 1e-9);
}

TEST_F(SplitJunction, EverywhereElseMoveToXY) {
  insert_on(1);
  for (const double x : {30.0, 51.5, 57.0}) {  // on `in`, on :j_0_1 (searched), on `out`
    bridge_->push(plant_with_front_at(x, 3.2, 4.0, car_), *lanes_, kStep);
    EXPECT_TRUE(sumo_.move_tos.empty()) << x;
  }
  EXPECT_EQ(sumo_.moves, 3);
  // Off the hidden lane by more than half its width.
  bridge_->push(plant_with_front_at(54.5, 1.5, 4.0, car_), *lanes_, kStep);
  EXPECT_TRUE(sumo_.move_tos.empty());
}

TEST_F(SplitJunction, TheFirstLanesChainIsAllMoveToXY) {
  insert_on(0);
  bridge_->push(plant_with_front_at(54.5, 0.0, 4.0, car_), *lanes_, kStep);  // on :j_1_0, which moveToXY searches
  EXPECT_TRUE(sumo_.move_tos.empty());
  EXPECT_EQ(sumo_.moves, 1);
}
