// The traffic the ego sees (traffic_view.hpp) and what it asks of the plan
// (traffic_rules.hpp), with the fake SUMO scripting leaders and lights; then closed
// loops on the fake's straight road behind a stopped car and at a red light.
#include <gtest/gtest.h>

#include <filesystem>

#include "cosim.hpp"
#include "cut_in.hpp"
#include "fake_sumo.hpp"
#include "model/vehicle.hpp"
#include "route_lanes.hpp"
#include "sim/step_record.hpp"
#include "traffic_rules.hpp"
#include "traffic_view.hpp"

using namespace advroad;
using advroad::testing::FakeSumo;
using advroad::testing::road_of;
namespace fs = std::filesystem;

namespace {

// Along x: edge a (60 m), a junction's internal lane (10 m), edge b (80 m).
FakeSumo junction_network() {
  FakeSumo sumo;
  sumo.add_lane("a", 0, {{0, 0}, {30, 0}, {60, 0}}, 10.0);
  sumo.add_lane(":j_0", 0, {{60, 0}, {70, 0}}, 10.0);
  sumo.add_lane("b", 0, {{70, 0}, {110, 0}, {150, 0}}, 10.0);
  sumo.link("a_0", "b_0", ":j_0_0", 'm');
  sumo.link(":j_0_0", "b_0");
  return sumo;
}


TEST(TrafficView, FindsTheNearestVehicleAheadAcrossTheJunction) {
  FakeSumo sumo = junction_network();
  sumo::RouteLanes lanes(sumo, {"a", "b"}, 0);
  const Road road = road_of(lanes);
  sumo.place("ego", "a_0", 20.0, 5.0);
  sumo.place("behind", "a_0", 10.0, 5.0);
  sumo.place("far", "b_0", 50.0, 2.0);
  sumo.place("near", "b_0", 20.0, 3.0);  // front at s = 90, rear at 85.48
  sumo.vehicles.at("near").emergency_decel = 7.5;
  sumo.place("beside", "a_0", 40.0, 0.0);
  sumo.vehicles.at("beside").front.y = 8.0;  // listed on a_0 but off the lane
  TrafficView view(sumo, lanes, "ego");
  EXPECT_DOUBLE_EQ(view.lane_start_s(2), 70.0);
  const TrafficSnapshot seen = view.observe(road, 20.0, 200.0);
  ASSERT_TRUE(seen.leader);
  EXPECT_EQ(seen.leader->id, "near");
  EXPECT_NEAR(seen.leader->rear_s, 90.0 - 4.52, 0.05);
  EXPECT_DOUBLE_EQ(seen.leader->speed, 3.0);
  EXPECT_DOUBLE_EQ(seen.leader->emergency_decel, 7.5);
  EXPECT_DOUBLE_EQ(seen.leader->decel, 4.5);
  EXPECT_EQ(seen.link_state, 'm');
  EXPECT_TRUE(seen.minor_link());
  EXPECT_FALSE(seen.signal);
  // Out of range: none.
  EXPECT_FALSE(view.observe(road, 20.0, 50.0).leader);
}

TEST(TrafficView, PutsTheSignalsStopLineAtTheLaneEnd) {
  FakeSumo sumo = junction_network();
  sumo::RouteLanes lanes(sumo, {"a", "b"}, 0);
  const Road road = road_of(lanes);
  sumo.place("ego", "a_0", 20.0, 5.0);
  sumo.next_signals["ego"] = {{"j", 0, 40.6, 'r'}};  // SUMO's distance along lane lengths
  TrafficView view(sumo, lanes, "ego");
  const TrafficSnapshot seen = view.observe(road, 20.0, 200.0);
  ASSERT_TRUE(seen.signal);
  EXPECT_DOUBLE_EQ(seen.signal->stop_line_s, 60.0);
  EXPECT_TRUE(seen.signal->red());
}

TEST(TrafficRules, WorstCaseLeaderAndStopLines) {
  const VehicleParams car;
  const double overhang = front_overhang(car);
  Scenario::Traffic traffic;
  TrafficSnapshot seen;
  seen.leader = LeaderView{"l", 100.0, 10.0, 4.52, 4.5, 9.0};
  TrafficLimits out = traffic_limits(seen, traffic, car, 50.0, 10.0);
  EXPECT_DOUBLE_EQ(out.limit.leader_s, 100.0 - overhang - 3.0);
  EXPECT_DOUBLE_EQ(out.limit.leader_b, 9.0);
  ASSERT_EQ(out.obstacles_s.size(), 1u);
  EXPECT_DOUBLE_EQ(out.obstacles_s[0], 100.0 - overhang - 3.0 + 100.0 / 18.0);
  // The worst case stops and stays.
  EXPECT_DOUBLE_EQ(out.limit.at(100.0), out.obstacles_s[0]);
  EXPECT_DOUBLE_EQ(out.limit.at(0.5), out.limit.leader_s + 5.0 - 0.5 * 9.0 * 0.25);
  traffic.leader_decel = Scenario::Traffic::LeaderDecel::decel;
  EXPECT_DOUBLE_EQ(traffic_limits(seen, traffic, car, 50.0, 10.0).limit.leader_b, 4.5);
  traffic.leader_decel = Scenario::Traffic::LeaderDecel::fixed;
  traffic.leader_decel_mps2 = 6.0;
  EXPECT_DOUBLE_EQ(traffic_limits(seen, traffic, car, 50.0, 10.0).limit.leader_b, 6.0);

  // Lights 60 m ahead of the front bumper at 10 m/s: red and yellow are stops; a yellow
  // 15 m ahead is too late for 3 m/s^2 (the ego goes); green is none.
  TrafficSnapshot light;
  light.signal = SignalView{"j", 'r', 50.0 + overhang + 60.0};
  out = traffic_limits(light, Scenario::Traffic{}, car, 50.0, 10.0);
  EXPECT_TRUE(out.stop_for_signal);
  EXPECT_DOUBLE_EQ(out.limit.stop_s, 50.0 + 60.0 - kStopLineMarginM);
  EXPECT_FALSE(std::isfinite(out.limit.leader_s));
  light.signal->state = 'y';
  EXPECT_TRUE(traffic_limits(light, Scenario::Traffic{}, car, 50.0, 10.0).stop_for_signal);
  light.signal->stop_line_s = 50.0 + overhang + 15.0;
  EXPECT_FALSE(traffic_limits(light, Scenario::Traffic{}, car, 50.0, 10.0).stop_for_signal);
  light.signal->state = 'G';
  out = traffic_limits(light, Scenario::Traffic{}, car, 50.0, 10.0);
  EXPECT_FALSE(out.stop_for_signal);
  EXPECT_FALSE(out.limit.active());
  EXPECT_TRUE(out.obstacles_s.empty());
}

class TrafficCoSim : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("advroad-traffic-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(base_);
    fs::create_directories(base_);
  }
  void TearDown() override { fs::remove_all(base_); }
  Scenario scenario(const std::string& terminal) const {
    Scenario sc;
    sc.file = "junction.yaml";
    sc.name = "junction";
    sc.sumo.net = "junction.net.xml";
    sc.ego.route = {"a", "b"};
    sc.ego.vehicle_file = default_vehicle_file();
    sc.controller.terminal = terminal;
    sc.controller.horizon_s = 2.0;
    sc.end.time_limit_s = 45.0;
    sc.outputs.dir = (base_ / terminal).string();
    sc.outputs.fcd = false;
    return sc;
  }
  fs::path base_;
};

// A car stopped on b: dd-envelope stops behind it with the standstill gap, and the
// gap (front bumper to its rear) never falls below it.
TEST_F(TrafficCoSim, StopsBehindAStoppedCar) {
  for (const std::string terminal : {"dd-envelope"}) {
    FakeSumo sumo = junction_network();
    sumo.place("stopped", "b_0", 30.0, 0.0);  // rear at s = 95.48
    const CoSimResult result = run_scenario(scenario(terminal), RunSettings{}, sumo);
    EXPECT_EQ(result.outcome, RunOutcome::time_limit) << terminal << ": " << result.message;
    ASSERT_TRUE(result.min_gap_m) << terminal;
    EXPECT_GE(*result.min_gap_m, 3.0 - 0.05) << terminal;
    EXPECT_LT(*result.min_gap_m, 3.5) << terminal;  // it did close up
    EXPECT_LT(result.run.records.back().v, 0.05) << terminal;
    EXPECT_EQ(result.run.metrics.road_departures, 0) << terminal;
    EXPECT_EQ(result.run.metrics.fallback_steps, 0) << terminal;
  }
}

// Red until t = 25 s (the ego waits at the line), then green: it goes and completes.
TEST_F(TrafficCoSim, WaitsAtARedLightAndGoesOnGreen) {
  FakeSumo sumo = junction_network();
  double waited_s = 0.0, closest_m = 1e9;
  const CoSimObserver script = [&](const StepRecord& record, const CoSimResult&) {
    const double to_line = 60.0 - sumo.vehicles.at("ego").front.x;
    if (to_line > 0) closest_m = std::min(closest_m, to_line);
    if (record.v < 0.05 && record.t < 25.0) waited_s += 0.05;
    if (to_line > 0) sumo.next_signals["ego"] = {{"j", 0, to_line, sumo.time() < 25.0 ? 'r' : 'G'}};
    else sumo.next_signals["ego"].clear();
  };
  Scenario sc = scenario("dd-envelope");
  sumo.next_signals["ego"] = {{"j", 0, 60.0 - sc.ego.depart_pos, 'r'}};  // the fake inserts the front there
  const CoSimResult result = run_scenario(sc, RunSettings{}, sumo, script);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  EXPECT_EQ(result.red_light_entries, 0);
  EXPECT_GT(waited_s, 8.0) << closest_m;
  EXPECT_GT(closest_m, 0.0);
  EXPECT_LT(closest_m, kStopLineMarginM + 0.5);  // it drove up to the line
  EXPECT_EQ(result.run.metrics.road_departures, 0);
}

}  // namespace

namespace {

// A light that changes when the ego's front bumper comes within `when_m` of the line
// (60 m along the fake's road), from green to `then`: the ego's speed there and
// whether it crossed on red.
struct LateChange {
  double min_speed_near_line = 1e9;
  CoSimResult result;
};

LateChange run_late_change(const Scenario& sc, double when_m, char then) {
  FakeSumo sumo = junction_network();
  LateChange out;
  sumo.next_signals["ego"] = {{"j", 0, 60.0 - sc.ego.depart_pos, 'G'}};
  const CoSimObserver script = [&](const StepRecord& record, const CoSimResult&) {
    const double to_line = 60.0 - sumo.vehicles.at("ego").front.x;
    if (std::abs(to_line) < 10.0) out.min_speed_near_line = std::min(out.min_speed_near_line, record.v);
    if (to_line > 0) sumo.next_signals["ego"] = {{"j", 0, to_line, to_line < when_m ? then : 'G'}};
    else sumo.next_signals["ego"].clear();
  };
  out.result = run_scenario(sc, RunSettings{}, sumo, script);
  return out;
}

}  // namespace

// Yellow 8 m before the line at about 10 m/s (it would need ~17 m at 3 m/s^2): the
// ego goes through without slowing down, and it was not a red light.
TEST_F(TrafficCoSim, GoesThroughAYellowLightTooLateToStopFor) {
  const LateChange run = run_late_change(scenario("dd-envelope"), 8.0, 'y');
  EXPECT_EQ(run.result.outcome, RunOutcome::completed) << run.result.message;
  EXPECT_EQ(run.result.red_light_entries, 0);
  EXPECT_EQ(run.result.yellow_entries, 1);
  EXPECT_GT(run.min_speed_near_line, 8.0);
}

// Red 3 m before the line: no car stops there; the ego goes on, and the crossing is
// counted.
TEST_F(TrafficCoSim, CountsARedLightItCouldNotStopFor) {
  const LateChange run = run_late_change(scenario("dd-envelope"), 3.0, 'r');
  EXPECT_EQ(run.result.outcome, RunOutcome::completed) << run.result.message;
  EXPECT_EQ(run.result.red_light_entries, 1);
  EXPECT_EQ(run.result.run.metrics.fallback_steps, 0);
}

// A yellow 50 m before the line at about 10 m/s: the ego can stop (it needs ~39 m at
// 80 % of its a_max), so it stops before the line, and nothing is entered on yellow.
TEST_F(TrafficCoSim, StopsForAYellowLightItCanStopFor) {
  Scenario sc = scenario("dd-envelope");
  sc.end.time_limit_s = 30.0;
  const LateChange run = run_late_change(sc, 50.0, 'y');
  EXPECT_EQ(run.result.outcome, RunOutcome::time_limit) << run.result.message;
  EXPECT_EQ(run.result.yellow_entries, 0);
  EXPECT_EQ(run.result.red_light_entries, 0);
  EXPECT_LT(run.result.run.records.back().v, 0.05);
  EXPECT_LT(run.result.run.records.back().s + front_overhang(load_vehicle(default_vehicle_file())), 60.0);
  EXPECT_EQ(run.result.run.records.back().signal, "y");
}

TEST(CutIn, TheGapCanBeKeptWhenBrakingStaysBehindTheLeadersWorstCase) {
  mpc::PathLimit limit;
  EXPECT_TRUE(can_keep_leader_gap(limit, 0.0, 20.0, 1.0));  // no leader
  // A stopped leader 40 m ahead: at 10 m/s the ego needs 50 m at 1 m/s^2, 25 m at 2.
  limit.leader_s = 40.0;
  limit.leader_v = 0.0;
  limit.leader_b = 9.0;
  EXPECT_FALSE(can_keep_leader_gap(limit, 0.0, 10.0, 1.0));
  EXPECT_TRUE(can_keep_leader_gap(limit, 0.0, 10.0, 2.0));
  EXPECT_FALSE(can_keep_leader_gap(limit, 41.0, 0.0, 2.0));  // already past it
  // A leader as fast as the ego that brakes as hard: the gap only has to hold now.
  limit.leader_v = 10.0;
  limit.leader_b = 1.0;
  EXPECT_TRUE(can_keep_leader_gap(limit, 39.0, 10.0, 1.0));
  // It brakes harder than the ego can: the ego needs the difference in stopping
  // distances, 50 - 5.56 = 44.4 m.
  limit.leader_b = 9.0;
  EXPECT_FALSE(can_keep_leader_gap(limit, 0.0, 10.0, 1.0));
  limit.leader_s = 45.0;
  EXPECT_TRUE(can_keep_leader_gap(limit, 0.0, 10.0, 1.0));
  // The stop line is no part of the check.
  limit.stop_s = 1.0;
  EXPECT_TRUE(can_keep_leader_gap(limit, 0.0, 10.0, 1.0));
}

TEST(CutIn, ANewLeaderTooCloseStartsACutInUntilTheGapCanBeKept) {
  CutInGuard guard(1.0);
  TrafficSnapshot seen;
  mpc::PathLimit limit;
  limit.leader_b = 9.0;
  const auto with = [&](const std::string& id, double leader_s) {
    seen.leader = LeaderView{id, leader_s + 5.0, 0.0, 4.5, 4.5, 9.0};
    limit.leader_s = leader_s;
    limit.leader_v = 0.0;
  };
  // A leader far enough ahead: none.
  with("a", 100.0);
  EXPECT_FALSE(guard.update(seen, limit, 0.0, 1.0, 10.0, 1.0));
  EXPECT_FALSE(guard.braking());
  // The same leader, now too close (it braked harder than assumed): outside the
  // guarantee, but no cut-in.
  with("a", 20.0);
  EXPECT_FALSE(guard.update(seen, limit, 0.0, 1.0, 10.0, 1.1));
  EXPECT_FALSE(guard.braking());
  // Another vehicle enters 20 m ahead: a cut-in, braking while it lasts, counted once.
  with("b", 20.0);
  const auto event = guard.update(seen, limit, 0.0, 1.0, 10.0, 1.2);
  ASSERT_TRUE(event);
  EXPECT_EQ(event->leader_id, "b");
  EXPECT_DOUBLE_EQ(event->gap_m, 24.0);
  EXPECT_DOUBLE_EQ(event->t, 1.2);
  EXPECT_TRUE(guard.braking());
  EXPECT_FALSE(guard.update(seen, limit, 0.5, 1.5, 9.0, 1.25));
  EXPECT_TRUE(guard.braking());
  // Slow enough: the gap can be kept, the controller takes over again.
  EXPECT_FALSE(guard.update(seen, limit, 1.0, 2.0, 5.0, 1.3));
  EXPECT_FALSE(guard.braking());
  // No leader, then one inside the gap at once: a cut-in (nothing was ahead).
  seen.leader.reset();
  limit.leader_s = mpc::PathLimit::kNone;
  EXPECT_FALSE(guard.update(seen, limit, 1.0, 2.0, 10.0, 1.4));
  with("c", 10.0);
  EXPECT_TRUE(guard.update(seen, limit, 1.0, 2.0, 10.0, 1.45));
  EXPECT_TRUE(guard.braking());
}

// A car that cuts in 10 m ahead of the ego at 7 m/s (driven by the test along the
// fake's road) while the ego drives at about 9 m/s: counted once, the ego brakes as
// hard as U(v) allows, never touches it, and completes the route after it.
TEST_F(TrafficCoSim, BrakesForACutInAndCountsIt) {
  FakeSumo sumo = junction_network();
  const VehicleParams car = load_vehicle(default_vehicle_file());
  constexpr double kCutterSpeed = 7.0;
  bool cut = false;
  const CoSimObserver script = [&](const StepRecord& record, const CoSimResult&) {
    const double ego_front = sumo.vehicles.at("ego").front.x;
    if (!cut && ego_front > 40.0) {
      sumo.place("cutter", "a_0", ego_front + 10.0 + 4.52, kCutterSpeed);
      cut = true;
      return;
    }
    if (!sumo.vehicles.count("cutter")) return;
    FakeSumo::Vehicle& v = sumo.vehicles.at("cutter");
    v.front.x += kCutterSpeed * 0.05;
    if (v.front.x > 149.0) sumo.vehicles.erase("cutter");
    else v.lane = v.front.x <= 60.0 ? "a_0" : v.front.x <= 70.0 ? ":j_0_0" : "b_0";
    (void)record;
  };
  Scenario sc = scenario("dd-envelope");
  const CoSimResult result = run_scenario(sc, RunSettings{}, sumo, script);
  EXPECT_EQ(result.outcome, RunOutcome::completed) << result.message;
  EXPECT_EQ(result.cut_ins, 1);
  ASSERT_TRUE(result.min_gap_m);
  EXPECT_GT(*result.min_gap_m, 5.0);
  int braking = 0;
  for (const StepRecord& r : result.run.records) {
    if (!r.cut_in) continue;
    ++braking;
    EXPECT_EQ(r.leader_id, "cutter");
    EXPECT_NEAR(r.a, car.accel_min, 0.05) << "t = " << r.t;  // on the straight U(v) leaves it all
  }
  std::printf("cut-in: %d braking steps, min gap %.2f m, %d fallback steps, min TTC %.2f s\n", braking, *result.min_gap_m,
              result.run.metrics.fallback_steps, result.min_ttc_s.value_or(-1.0));
  EXPECT_GT(braking, 10);
  EXPECT_EQ(result.run.metrics.road_departures, 0);
  const std::vector<StepRecord> log = read_log_csv((fs::path(sc.outputs.dir) / "log.csv").string());
  ASSERT_EQ(log.size(), result.run.records.size());
  int logged = 0;
  for (const StepRecord& r : log) logged += r.cut_in;
  EXPECT_EQ(logged, braking);
}
