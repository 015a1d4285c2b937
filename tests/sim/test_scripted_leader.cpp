// The scripted leader (sim/scripted_leader.hpp): its longitudinal model, and the
// closed loop behind it, fed as the plugin feeds a SUMO leader.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/error.hpp"
#include "mpc/controller.hpp"
#include "sim/closed_loop.hpp"
#include "sim/scripted_leader.hpp"

using namespace advroad;

namespace {

constexpr double kTs = 0.05;

Road straight_road(double length, double limit = 13.89) {
  const RoadPiece pieces[] = {RoadPiece::straight(length, limit)};
  return Road::from_pieces({0, 0, 0}, pieces);
}

struct LeaderRun {
  RunResult run;
  double leader_s = 0.0;
};

LeaderRun drive_behind(const Road& road, const std::string& terminal, const ScriptedLeaderSpec& spec, double start_v = 0.0,
                       double time_limit = 60.0) {
  const VehicleParams car;
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = parse_terminal(terminal);
  config.horizon_s = 2.0;
  MpcController mpc(config, car);
  const PlantParams params = load_plant(default_plant_file());
  Plant plant(params);
  ClosedLoopOptions options;
  options.start_s = 1.0;
  options.start_v = start_v;
  options.time_limit_s = time_limit;
  ScriptedLeader leader(spec, options.start_s + front_overhang_of(car));
  options.leader = &leader;
  LeaderRun out{run_closed_loop(road, mpc, plant, car, options), 0.0};
  out.leader_s = leader.rear_s();
  std::printf("%s: %s, min gap %.3f m, collisions %d, departures %d, fallbacks %d\n", terminal.c_str(),
              outcome_name(out.run.end).c_str(), out.run.min_gap_m.value_or(NAN), out.run.collisions,
              out.run.metrics.road_departures, out.run.metrics.fallback_steps);
  return out;
}

}  // namespace

TEST(ScriptedLeader, BrakesStopsStandsAndSpeedsUpAgain) {
  ScriptedLeaderSpec spec;
  spec.start_gap_m = 10.0;
  spec.speed_mps = 10.0;
  spec.accel_mps2 = 2.0;
  spec.brakings = {{1.0, 5.0, 4.0}};  // stops after 2 s (10 m), stands for 2 s
  ScriptedLeader leader(spec, 0.0);
  double t = 0.0;
  for (; t < 1.0 - 1e-9; t += kTs) leader.advance(t, kTs);
  EXPECT_NEAR(leader.rear_s(), 20.0, 1e-9);
  for (; t < 5.0 - 1e-9; t += kTs) leader.advance(t, kTs);
  EXPECT_NEAR(leader.rear_s(), 30.0, 1e-9);  // the exact stopping distance v^2 / (2 b)
  EXPECT_EQ(leader.speed(), 0.0);
  for (; t < 12.0 - 1e-9; t += kTs) leader.advance(t, kTs);
  EXPECT_NEAR(leader.speed(), 10.0, 1e-12);   // 5 s at 2 m/s^2, then held
  EXPECT_NEAR(leader.rear_s(), 30.0 + 25.0 + 20.0, 1e-9);
}

TEST(ScriptedLeader, WorstCaseStoppingPointNeverMovesBack) {
  ScriptedLeaderSpec spec;
  spec.speed_mps = 12.0;
  spec.worst_decel_mps2 = 6.0;
  spec.brakings = {{0.5, 6.0, 1.0}, {2.0, 3.0, 1.5}, {5.0, 6.0, 10.0}};
  ScriptedLeader leader(spec, 0.0);
  const VehicleParams car;
  double last = -1e9;
  for (double t = 0.0; t < 20.0; t += kTs) {
    const double stop = leader.limits(car).obstacles_s.front();
    EXPECT_GE(stop, last - 1e-9) << "t = " << t;
    last = stop;
    leader.advance(t, kTs);
  }
}

TEST(ScriptedLeader, LimitsAreThePluginsLeaderConstraint) {
  const VehicleParams car;
  const LeaderLimits l = leader_limits(50.0, 8.0, 4.0, 3.0, car);
  const double overhang = car.rear_to_centre + car.half_length();
  EXPECT_DOUBLE_EQ(l.limit.leader_s, 50.0 - overhang - 3.0);
  EXPECT_DOUBLE_EQ(l.limit.leader_v, 8.0);
  EXPECT_DOUBLE_EQ(l.limit.leader_b, 4.0);
  ASSERT_EQ(l.obstacles_s.size(), 1u);
  EXPECT_DOUBLE_EQ(l.obstacles_s[0], 50.0 - overhang - 3.0 + 64.0 / 8.0);
}

TEST(ScriptedLeader, BadInputNamesTheOption) {
  ScriptedLeaderSpec spec;
  spec.worst_decel_mps2 = 0.0;
  try {
    validate(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--leader-decel"), std::string::npos) << e.what();
  }
  spec = {};
  spec.brakings = {{1.0, spec.worst_decel_mps2 + 1.0, 1.0}};
  EXPECT_THROW(validate(spec), InputError);
}

// A car 20 m ahead at 8 m/s brakes at b_L = 9 m/s^2 (far harder than the ego's
// 1.6 m/s^2) and stands 10 s, then drives on: the ego keeps the standstill gap,
// waits, and completes the road.
TEST(ScriptedLeader, EnvelopeFollowsAnEmergencyStopWithoutContact) {
  ScriptedLeaderSpec spec;
  spec.start_gap_m = 20.0;
  spec.speed_mps = 8.0;
  spec.brakings = {{6.0, 9.0, 11.0}};
  const LeaderRun r = drive_behind(straight_road(250), "dd-envelope", spec, 0.0, 90.0);
  EXPECT_EQ(r.run.end, RunOutcome::completed);
  EXPECT_EQ(r.run.collisions, 0);
  ASSERT_TRUE(r.run.min_gap_m.has_value());
  EXPECT_GT(*r.run.min_gap_m, 0.5 * spec.standstill_gap_m);
  EXPECT_EQ(r.run.metrics.road_departures, 0);
  EXPECT_EQ(r.run.metrics.fallback_steps, 0);
  // It did wait: the log's gaps and leader speeds are filled in.
  double min_speed = 1e9;
  for (const StepRecord& s : r.run.records) min_speed = std::min(min_speed, s.leader_speed);
  EXPECT_EQ(min_speed, 0.0);
}

// A car standing 40 m ahead: dd-envelope stops behind it (its stopping point is an
// obstacle of the envelope). The stage constraints alone, which every variant has, see
// only 2 s ahead, less than the ego needs to stop at 1.6 m/s^2: dd-adaptive, whose
// terminal set ignores obstacles, is outside the guarantee (printed, not asserted).
TEST(ScriptedLeader, EnvelopeStopsBehindAStandingCar) {
  ScriptedLeaderSpec spec;
  spec.start_gap_m = 40.0;
  spec.speed_mps = 0.0;
  const LeaderRun r = drive_behind(straight_road(200), "dd-envelope", spec, 0.0, 30.0);
  EXPECT_EQ(r.run.collisions, 0);
  EXPECT_EQ(r.run.end, RunOutcome::time_limit);
  EXPECT_GT(*r.run.min_gap_m, 0.5 * spec.standstill_gap_m);
  EXPECT_LT(*r.run.min_gap_m, 2.0 * spec.standstill_gap_m);  // it did drive up to the car
  drive_behind(straight_road(200), "dd-adaptive", spec, 0.0, 30.0);
}

// Contact ends the run as a collision: a stopped car 1 m ahead of a fast ego.
TEST(ScriptedLeader, ContactIsACollision) {
  ScriptedLeaderSpec spec;
  spec.start_gap_m = 1.0;
  spec.speed_mps = 0.0;
  const LeaderRun r = drive_behind(straight_road(200), "dd-envelope", spec, 8.0, 10.0);
  EXPECT_EQ(r.run.end, RunOutcome::collision);
  EXPECT_EQ(r.run.collisions, 1);
  EXPECT_LE(*r.run.min_gap_m, 0.0);
}
