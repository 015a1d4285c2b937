// The ego's vehicle and route (issue #18): the scenario keys ego.vclass, ego.type,
// ego.from / ego.to / ego.via and their errors; the lane walk for a vehicle class;
// the piecewise routing and the ego's vType, on the fake SUMO.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "ego_vehicle.hpp"
#include "fake_sumo.hpp"
#include "model/error.hpp"
#include "route_lanes.hpp"
#include "scenario.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
using advroad::testing::error_of;
namespace fs = std::filesystem;

namespace {

class EgoKeys : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("advroad-ego-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "x.net.xml") << "<net/>";
  }
  void TearDown() override { fs::remove_all(dir_); }
  Scenario load(const std::string& ego) {
    const fs::path p = dir_ / "s.yaml";
    std::ofstream(p) << "name: t\nsumo:\n  net: x.net.xml\nego:\n" << ego;
    return load_scenario(p.string());
  }
  std::string error_of(const std::string& ego) {
    try {
      load(ego);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

// a (2 lanes: 0 for all, 1 bus only) -> b (bus only) -> c; and a -> d -> c for all.
FakeSumo bus_network() {
  FakeSumo sumo;
  sumo.add_lane("a", 0, {{0, 0}, {100, 0}});
  sumo.add_lane("a", 1, {{0, 3}, {100, 3}});
  sumo.add_lane("b", 0, {{100, 3}, {200, 3}});
  sumo.add_lane("c", 0, {{200, 3}, {300, 3}});
  sumo.add_lane("d", 0, {{100, 0}, {200, 0}});
  sumo.lanes["a_1"].allowed = {"bus"};
  sumo.lanes["a_1"].disallowed = {"passenger", "truck", "bicycle"};
  sumo.lanes["b_0"].allowed = {"bus"};
  sumo.lanes["b_0"].disallowed = {"passenger", "truck", "bicycle"};
  sumo.link("a_0", "b_0");
  sumo.link("a_1", "b_0");
  sumo.link("b_0", "c_0");
  sumo.link("a_0", "d_0");
  sumo.link("d_0", "c_0");
  return sumo;
}


}  // namespace

TEST_F(EgoKeys, DefaultsAndRoutedForm) {
  const Scenario given = load("  route: [a, b]\n");
  EXPECT_EQ(given.ego.vclass, "passenger");
  EXPECT_TRUE(given.ego.type.empty());
  const Scenario routed = load("  from: a\n  to: c\n  via: [b]\n  vclass: bus\n");
  EXPECT_TRUE(routed.ego.route.empty());
  EXPECT_EQ(routed.ego.from, "a");
  EXPECT_EQ(routed.ego.to, "c");
  EXPECT_EQ(routed.ego.via, (std::vector<std::string>{"b"}));
  EXPECT_EQ(routed.ego.vclass, "bus");
  EXPECT_EQ(load("  route: [a]\n  type: my_bus\n").ego.type, "my_bus");
}

TEST_F(EgoKeys, InconsistentOrUnknownValuesNameTheKey) {
  EXPECT_NE(error_of("  route: [a]\n  from: a\n  to: b\n").find("ego.route and ego.from/ego.to/ego.via exclude each other"),
            std::string::npos);
  EXPECT_NE(error_of("  from: a\n").find("s.yaml: ego.to is required with ego.from"), std::string::npos);
  EXPECT_NE(error_of("  to: a\n").find("s.yaml: ego.from is required"), std::string::npos);
  EXPECT_NE(error_of("  via: [a]\n").find("ego.from is required"), std::string::npos);
  EXPECT_NE(error_of("  id: e\n").find("key 'ego.route' is required (a list of edge ids), or ego.from and ego.to"),
            std::string::npos);
  EXPECT_NE(error_of("  route: [a]\n  vclass: buss\n").find("s.yaml: ego.vclass: unknown SUMO vehicle class 'buss' (did you mean 'bus'?)"),
            std::string::npos);
  EXPECT_NE(error_of("  route: [a]\n  vclass: bus\n  type: t\n").find("ego.vclass and ego.type exclude each other"),
            std::string::npos);
  EXPECT_NE(error_of("  route: [a]\n  vclas: bus\n").find("did you mean 'vclass'?"), std::string::npos);
}

TEST(EgoLanes, ALaneOfAnotherClassIsNamedWhereTheRouteBreaks) {
  FakeSumo sumo = bus_network();
  // A bus may take its lane onto the busway; a passenger car may not, from either lane.
  EXPECT_EQ(sumo::RouteLanes(sumo, {"a", "b", "c"}, 1, "bus").lanes().size(), 3u);
  EXPECT_EQ(sumo::RouteLanes(sumo, {"a", "b", "c"}, 0, "bus").lanes().size(), 3u);
  EXPECT_EQ(error_of([&] { sumo::RouteLanes(sumo, {"a", "b", "c"}, 0, "passenger"); }),
            "ego route cannot be driven by vehicle class 'passenger': from lane 'a_0' (edge 'a') to edge 'b' it passes lane "
            "'b_0', which allows only bus");
  EXPECT_EQ(error_of([&] { sumo::RouteLanes(sumo, {"a", "d", "c"}, 1, "passenger"); }),
            "the ego's lane 'a_1' (edge 'a', ego.lane 1) does not allow vehicle class 'passenger', it allows only bus; "
            "ego.lane 0 does");
  // Without a class (the old behaviour) and for "ignoring", every lane goes.
  EXPECT_EQ(sumo::RouteLanes(sumo, {"a", "b", "c"}, 0).lanes().size(), 3u);
  EXPECT_EQ(sumo::RouteLanes(sumo, {"a", "b", "c"}, 0, "ignoring").lanes().size(), 3u);
}

TEST(EgoLanes, PermissionsAsSumoListsThem) {
  FakeSumo sumo = bus_network();
  // Open to all: SUMO lists either nothing or everything as allowed, by version.
  EXPECT_TRUE(sumo::lane_allows(sumo, "a_0", "passenger"));
  sumo.lanes["a_0"].allowed = {"passenger", "bus", "truck"};
  EXPECT_TRUE(sumo::lane_allows(sumo, "a_0", "passenger"));
  // Closed to all: nothing allowed, everything disallowed.
  sumo.lanes["a_0"].allowed = {};
  sumo.lanes["a_0"].disallowed = {"passenger", "bus"};
  EXPECT_FALSE(sumo::lane_allows(sumo, "a_0", "passenger"));
  EXPECT_EQ(sumo::lane_permissions(sumo, "a_0"), "no class");
  sumo.lanes["a_0"].allowed = {"passenger", "bus", "truck"};
  sumo.lanes["a_0"].disallowed = {"bicycle"};
  EXPECT_EQ(sumo::lane_permissions(sumo, "a_0"), "all but bicycle");
}

TEST(EgoRouting, PiecewiseThroughViaEdges) {
  FakeSumo sumo = bus_network();
  EXPECT_EQ(route_through(sumo, "a", {}, "c", "DEFAULT_VEHTYPE", "passenger"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(route_through(sumo, "a", {"d"}, "c", "DEFAULT_VEHTYPE", "passenger"), (std::vector<std::string>{"a", "d", "c"}));
  EXPECT_EQ(route_through(sumo, "a", {}, "a", "DEFAULT_VEHTYPE", "passenger"), (std::vector<std::string>{"a"}));
  EXPECT_EQ(error_of([&] { route_through(sumo, "c", {}, "a", "DEFAULT_VEHTYPE", "bus"); }),
            "SUMO's router finds no route for vehicle class 'bus' from edge 'c' to edge 'a'");
}

TEST(EgoRouting, TheEgosTypeAndRouteInSumo) {
  FakeSumo sumo = bus_network();
  Scenario sc;
  sc.file = "s.yaml";
  sc.sumo.net = "x.net.xml";
  sc.ego.vehicle_file = "vehicle.yaml";
  sc.ego.from = "a";
  sc.ego.via = {"d"};
  sc.ego.to = "c";
  sc.ego.vclass = "bus";
  VehicleParams car;
  car.length = 4.52;
  car.width = 1.817;
  const EgoVehicle ego = prepare_ego_vehicle(sumo, sc, car);
  EXPECT_EQ(ego.route, (std::vector<std::string>{"a", "d", "c"}));
  EXPECT_EQ(ego.vclass, "bus");
  EXPECT_EQ(sumo.types.at(ego.type).vclass, "bus");
  EXPECT_DOUBLE_EQ(sumo.types.at(ego.type).length, 4.52);
  EXPECT_DOUBLE_EQ(sumo.types.at(ego.type).width, 1.817);

  sc.ego.to = "nowhere";
  EXPECT_EQ(error_of([&] { prepare_ego_vehicle(sumo, sc, car); }),
            "s.yaml: ego.to: edge 'nowhere' is not in the network x.net.xml (did you mean 'a'?)");
  sc.ego.to = "c";
  sc.ego.vclass = "drone";  // newer than the SUMO the fake plays
  EXPECT_NE(error_of([&] { prepare_ego_vehicle(sumo, sc, car); }).find("s.yaml: ego.vclass: this SUMO does not know vehicle class 'drone'"),
            std::string::npos);

  // A vType of the scenario's files: used as it is when its size is the car's.
  sumo.types["my_bus"] = {4.52, 1.817, "bus"};
  sumo.types["city_bus"] = {12.0, 2.55, "bus"};
  sc.ego.type = "my_bus";
  const EgoVehicle typed = prepare_ego_vehicle(sumo, sc, car);
  EXPECT_EQ(typed.type, "my_bus");
  EXPECT_EQ(typed.vclass, "bus");
  sc.ego.type = "city_bus";
  EXPECT_EQ(error_of([&] { prepare_ego_vehicle(sumo, sc, car); }),
            "s.yaml: ego.type 'city_bus' is 12.000 m long and 2.550 m wide, the car of vehicle.yaml is 4.520 m long and 1.817 m "
            "wide: make them equal");
  sc.ego.type = "my_buss";
  EXPECT_EQ(error_of([&] { prepare_ego_vehicle(sumo, sc, car); }),
            "s.yaml: ego.type 'my_buss' is not a vType of the scenario's SUMO files (did you mean 'my_bus'?)");
}

TEST(EgoLanes, TheLaneChangesARouteNeedsAreMade) {
  // e (2 lanes): only e_1 leads to f; f (2 lanes): only f_0 leads to g.
  FakeSumo sumo;
  for (int i = 0; i < 2; ++i) {
    sumo.add_lane("e", i, {{0, 3.0 * i}, {100, 3.0 * i}});
    sumo.add_lane("f", i, {{100, 3.0 * i}, {200, 3.0 * i}});
  }
  sumo.add_lane("g", 0, {{200, 0}, {300, 0}});
  sumo.link("e_1", "f_1");
  sumo.link("f_0", "g_0");
  EXPECT_EQ(sumo::RouteLanes(sumo, {"e", "f"}, 1).lanes().size(), 2u);  // in lane: no change
  EXPECT_EQ(sumo::RouteLanes(sumo, {"e", "f"}, 0).lane_changes().size(), 1u);
  const sumo::RouteLanes both(sumo, {"e", "f", "g"}, 0);
  ASSERT_EQ(both.lane_changes().size(), 2u);
  EXPECT_EQ(both.lane_changes()[0].to_lane, "e_1");
  EXPECT_EQ(both.lane_changes()[1].to_lane, "f_0");
  // A lane the class may not use is no way round: the route is not connected for it.
  sumo.lanes["e_1"].allowed = {"bus"};
  sumo.lanes["e_1"].disallowed = {"passenger"};
  EXPECT_EQ(error_of([&] { sumo::RouteLanes(sumo, {"e", "f"}, 0, "passenger"); }),
            "ego route is not connected: no connection from lane 'e_0' (edge 'e') to edge 'f'");
}
