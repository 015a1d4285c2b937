// The ego at a minor link (SPEC 8.2; yield_rule.hpp): what it sees of the foes
// (traffic_view.hpp), when the stop line is a stop, and closed loops on the fake's
// junction with a foe approach crossing the ego's path.
#include <gtest/gtest.h>

#include <filesystem>

#include "cosim.hpp"
#include "fake_sumo.hpp"
#include "model/vehicle.hpp"
#include "route_lanes.hpp"
#include "sim/step_record.hpp"
#include "traffic_rules.hpp"
#include "traffic_view.hpp"
#include "yield_rule.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
using advroad::testing::road_of;
namespace fs = std::filesystem;

namespace {

// Along x: edge a (60 m), the junction's internal lane (10 m), edge b (80 m); the
// foe approach c from the south (55 m, ending 5 m below the ego's path), whose link
// through the internal lane :j_1_0 crosses the ego's and has right of way.
FakeSumo crossing_network(char ego_link) {
  FakeSumo sumo;
  sumo.add_lane("a", 0, {{0, 0}, {30, 0}, {60, 0}}, 10.0);
  sumo.add_lane(":j_0", 0, {{60, 0}, {70, 0}}, 10.0);
  sumo.add_lane("b", 0, {{70, 0}, {110, 0}, {150, 0}}, 10.0);
  sumo.add_lane("c", 0, {{65, -60}, {65, -5}}, 13.89);
  sumo.add_lane(":j_1", 0, {{65, -5}, {65, 5}}, 13.89);
  sumo.add_lane("d", 0, {{65, 5}, {65, 60}}, 13.89);
  sumo.link("a_0", "b_0", ":j_0_0", ego_link);
  sumo.link(":j_0_0", "b_0");
  sumo.link("c_0", "d_0", ":j_1_0", 'M');
  sumo.link(":j_1_0", "d_0");
  sumo.lanes.at("a_0").foes["b_0"] = {"c_0"};
  sumo.lanes.at(":j_0_0").internal_foes = {":j_1_0"};
  return sumo;
}


TEST(MinorLink, TheViewTimesTheFoesToTheJunction) {
  FakeSumo sumo = crossing_network('m');
  sumo::RouteLanes lanes(sumo, {"a", "b"}, 0);
  const Road road = road_of(lanes);
  sumo.place("ego", "a_0", 20.0, 5.0);
  TrafficView view(sumo, lanes, "ego");
  TrafficSnapshot seen = view.observe(road, 20.0, 200.0);
  ASSERT_TRUE(seen.minor);
  EXPECT_EQ(seen.minor->from_lane, "a_0");
  EXPECT_DOUBLE_EQ(seen.minor->stop_line_s, 60.0);
  EXPECT_FALSE(std::isfinite(seen.minor->foe_arrival_s));  // no foe
  EXPECT_FALSE(seen.minor->stop_first());

  // 15 m before its line at 10 m/s, at 2.6 m/s^2: 15 = 10 t + 1.3 t^2.
  sumo.place("foe", "c_0", 40.0, 10.0);
  sumo.place("far", "c_0", 10.0, 10.0);
  seen = view.observe(road, 20.0, 200.0);
  ASSERT_TRUE(seen.minor);
  EXPECT_NEAR(seen.minor->foe_arrival_s, (std::sqrt(100.0 + 2 * 2.6 * 15.0) - 10.0) / 2.6, 1e-9);
  EXPECT_EQ(seen.minor->foe_id, "foe");
  // One standing 1 m before its line may start at any moment.
  sumo.place("foe", "c_0", 54.0, 0.0);
  EXPECT_NEAR(view.observe(road, 20.0, 200.0).minor->foe_arrival_s, std::sqrt(2.0 / 2.6), 1e-9);
  // One in the junction, on the crossing internal lane: now.
  sumo.place("inside", ":j_1_0", 3.0, 5.0);
  seen = view.observe(road, 20.0, 200.0);
  EXPECT_DOUBLE_EQ(seen.minor->foe_arrival_s, 0.0);
  EXPECT_EQ(seen.minor->foe_id, "inside");
  // Past the line the ego is in the junction: nothing to yield to.
  sumo.place("ego", ":j_0_0", 2.0, 5.0);
  seen = view.observe(road, 62.0, 200.0);
  EXPECT_EQ(seen.link_state, 'm');
  EXPECT_FALSE(seen.minor);
}

MinorLinkView link_at(char state, double foe_arrival_s) {
  MinorLinkView link;
  link.state = state;
  link.from_lane = "a_0";
  link.stop_line_s = 60.0;
  link.foe_arrival_s = foe_arrival_s;
  return link;
}

TEST(MinorLink, TheEgoArrivesAtItsAMaxUpToTheSpeedLimit) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(YieldRule::ego_arrival_s(30.0, 10.0, 1.6, inf), (std::sqrt(100.0 + 2 * 1.6 * 30.0) - 10.0) / 1.6, 1e-12);
  EXPECT_DOUBLE_EQ(YieldRule::ego_arrival_s(100.0, 10.0, 1.6, 10.0), 10.0);  // at the limit already
  EXPECT_DOUBLE_EQ(YieldRule::ego_arrival_s(100.0, 0.0, 2.0, 8.0), 4.0 + 84.0 / 8.0);  // 16 m to reach 8 m/s
  EXPECT_DOUBLE_EQ(YieldRule::ego_arrival_s(-1.0, 3.0, 1.6, 10.0), 0.0);
}

TEST(MinorLink, AYieldLinkIsAStopWhileAFoeComesBeforeTheEgoHasCrossed) {
  const VehicleParams car;
  const double overhang = front_overhang(car);
  Scenario::Traffic traffic;
  EXPECT_DOUBLE_EQ(traffic.yield_gap_s, 5.0);
  YieldRule rule(traffic);
  TrafficSnapshot seen;
  seen.minor = link_at('m', std::numeric_limits<double>::infinity());
  EXPECT_FALSE(rule.must_stop(seen, car, 10.0, 10.0));  // clear: it goes
  // Its front 50 - overhang before the line at 10 m/s: at the line after t_ego.
  const double t_ego = YieldRule::ego_arrival_s(50.0 - overhang, 10.0, car.a_comb_max, seen.minor->speed_limit);
  seen.minor->foe_arrival_s = t_ego + 5.5;
  EXPECT_FALSE(rule.must_stop(seen, car, 10.0, 10.0));
  seen.minor->foe_arrival_s = t_ego + 4.5;
  EXPECT_TRUE(rule.must_stop(seen, car, 10.0, 10.0));  // within the gap after the ego
  seen.minor->foe_arrival_s = 1.0;
  EXPECT_TRUE(rule.must_stop(seen, car, 10.0, 10.0));  // before the ego: it passes first
  TrafficLimits out = traffic_limits(seen, traffic, car, 10.0, 10.0, true);
  EXPECT_TRUE(out.stop_for_minor_link);
  EXPECT_DOUBLE_EQ(out.limit.stop_s, 60.0 - kStopLineMarginM - overhang);
  ASSERT_EQ(out.obstacles_s.size(), 1u);
  EXPECT_DOUBLE_EQ(out.obstacles_s[0], out.limit.stop_s);
  // Too close to stop before the line at 10 m/s: committed, it clears the junction.
  EXPECT_FALSE(rule.must_stop(seen, car, 60.0 - overhang - 10.0, 10.0));
  // A longer gap asked for: t_ego + 5.5 s is not clear either.
  traffic.yield_gap_s = 6.0;
  seen.minor->foe_arrival_s = t_ego + 5.5;
  EXPECT_TRUE(YieldRule(traffic).must_stop(seen, car, 10.0, 10.0));
  // No minor link: no stop, whatever `yield` says.
  EXPECT_FALSE(traffic_limits(TrafficSnapshot{}, traffic, car, 10.0, 10.0, true).limit.active());
}

TEST(MinorLink, AStopSignIsAStopUntilTheEgoRestedAtTheLine) {
  const VehicleParams car;
  const double overhang = front_overhang(car);
  YieldRule rule{Scenario::Traffic{}};
  TrafficSnapshot seen;
  seen.minor = link_at('s', std::numeric_limits<double>::infinity());
  EXPECT_TRUE(seen.minor->stop_first());
  EXPECT_TRUE(rule.must_stop(seen, car, 10.0, 10.0));                    // clear, but not stopped yet
  EXPECT_TRUE(rule.must_stop(seen, car, 60.0 - overhang - 1.0, 0.5));    // at the line, still rolling
  EXPECT_TRUE(rule.must_stop(seen, car, 60.0 - overhang - 8.0, 0.0));    // at rest, short of the line
  EXPECT_FALSE(rule.must_stop(seen, car, 60.0 - overhang - 1.0, 0.05));  // at rest at the line: clear, go
  EXPECT_FALSE(rule.must_stop(seen, car, 60.0 - overhang - 0.8, 1.0));   // and it stays gone
  seen.minor->foe_arrival_s = 1.0;
  EXPECT_TRUE(rule.must_stop(seen, car, 60.0 - overhang - 0.8, 1.0));    // unless a foe comes
  seen.minor->foe_arrival_s = std::numeric_limits<double>::infinity();
  seen.minor->from_lane = "a2_0";  // the next stop sign: stop again
  seen.minor->stop_line_s = 200.0;
  EXPECT_TRUE(rule.must_stop(seen, car, 140.0, 10.0));
  // An all-way stop too.
  seen.minor->state = 'w';
  EXPECT_TRUE(YieldRule(Scenario::Traffic{}).must_stop(seen, car, 140.0, 10.0));
}

class YieldCoSim : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("advroad-yield-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(base_);
    fs::create_directories(base_);
  }
  void TearDown() override { fs::remove_all(base_); }
  Scenario scenario() const {
    Scenario sc;
    sc.file = "junction.yaml";
    sc.name = "junction";
    sc.sumo.net = "junction.net.xml";
    sc.ego.route = {"a", "b"};
    sc.ego.vehicle_file = default_vehicle_file();
    sc.controller.terminal = "dd-envelope";
    sc.controller.horizon_s = 2.0;
    sc.end.time_limit_s = 45.0;
    sc.outputs.dir = (base_ / "run").string();
    sc.outputs.fcd = false;
    return sc;
  }
  // Runs with a foe held 1 s from its line until `foe_until_s` (then gone): the ego's
  // time at rest before the line, how close it came, its least speed near the line.
  struct Run {
    CoSimResult result;
    double waited_s = 0.0, closest_m = 1e9, min_speed_near_line = 1e9, entered_at_s = -1.0;
  };
  Run run(char ego_link, double foe_until_s) {
    FakeSumo sumo = crossing_network(ego_link);
    if (foe_until_s > 0) sumo.place("foe", "c_0", 50.0, 5.0);
    Run out;
    const CoSimObserver script = [&](const StepRecord& record, const CoSimResult&) {
      const double to_line = 60.0 - sumo.vehicles.at("ego").front.x;
      if (to_line > 0) out.closest_m = std::min(out.closest_m, to_line);
      if (to_line > 0 && record.v < 0.05) out.waited_s += 0.05;
      if (to_line <= 0 && out.entered_at_s < 0) out.entered_at_s = sumo.time();
      if (std::abs(to_line) < 10.0) out.min_speed_near_line = std::min(out.min_speed_near_line, record.v);
      if (sumo.vehicles.count("foe") && sumo.time() >= foe_until_s) sumo.vehicles.erase("foe");
    };
    out.result = run_scenario(scenario(), RunSettings{}, sumo, script);
    return out;
  }
  fs::path base_;
};

// A clear yield link: crossed without slowing down.
TEST_F(YieldCoSim, CrossesAClearYieldLinkWithoutStopping) {
  const Run r = run('m', 0.0);
  EXPECT_EQ(r.result.outcome, RunOutcome::completed) << r.result.message;
  EXPECT_GT(r.min_speed_near_line, 8.0);
  EXPECT_EQ(r.result.run.metrics.road_departures, 0);
}

// A foe coming until t = 20 s: the ego waits at the line, and goes once it is gone.
TEST_F(YieldCoSim, WaitsAtAYieldLineWhileAFoeComesThenGoes) {
  const Run r = run('m', 20.0);
  EXPECT_EQ(r.result.outcome, RunOutcome::completed) << r.result.message;
  EXPECT_GT(r.waited_s, 5.0);
  EXPECT_GT(r.closest_m, 0.0);
  EXPECT_LT(r.closest_m, kStopLineMarginM + 0.5);  // it drove up to the line
  EXPECT_GE(r.entered_at_s, 20.0);
  EXPECT_EQ(r.result.run.metrics.road_departures, 0);
}

// A stop sign with no foe: the ego comes to rest at the line, then goes.
TEST_F(YieldCoSim, StopsAtAStopSignFirstThenGoes) {
  const Run r = run('s', 0.0);
  EXPECT_EQ(r.result.outcome, RunOutcome::completed) << r.result.message;
  EXPECT_LT(r.min_speed_near_line, YieldRule::kStoppedSpeed);
  EXPECT_LT(r.closest_m, YieldRule::kAtLineM);
  EXPECT_GT(r.closest_m, 0.0);
  EXPECT_EQ(r.result.run.metrics.road_departures, 0);
}

}  // namespace
