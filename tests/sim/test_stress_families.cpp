// The harder stress families (issue 19 item 2) and the adversarial leader (issue 17
// item 6), a few short roads each with dd-envelope, whose guarantee covers them all.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/stress.hpp"

using namespace advroad;

namespace {

StressSetup short_roads(double horizon_s = 2.0) {
  StressSetup setup;
  setup.mpc = load_mpc_config(default_mpc_file());
  setup.mpc.horizon_s = horizon_s;
  setup.plant = load_plant(default_plant_file());
  setup.road.length_m = 55.0;
  setup.road.straight_start_m = 10.0;
  setup.road.ts = setup.mpc.ts;
  setup.time_limit_s = 60.0;
  return setup;
}

StressOutcome run(const StressSetup& setup, int road, const char* what) {
  const StressOutcome o = run_stress_case(setup, {road, "dd-envelope"});
  std::printf("%s road %d: %s, departures %d, fallbacks %d (fail-safe %d), min margin %.3f m, mean speed %.2f m/s%s\n", what,
              road, o.end.c_str(), o.road_departures, o.fallback_steps, o.failsafe_steps, o.min_edge_margin_m,
              o.mean_speed_mps, o.leader ? (", min gap " + std::to_string(o.min_gap_m) + " m").c_str() : "");
  return o;
}

void expect_safe(const StressOutcome& o) {
  EXPECT_TRUE(o.completed) << o.end;
  EXPECT_EQ(o.road_departures, 0);
  EXPECT_EQ(o.failsafe_steps, 0);
  EXPECT_EQ(o.collisions, 0);
}

}  // namespace

TEST(StressFamilies, DefaultsAreTheRateBoundedRoadsFromRest) {
  const StressSetup setup;
  EXPECT_TRUE(setup.road.rate_bound);
  EXPECT_EQ(setup.start_v, 0.0);
  EXPECT_FALSE(setup.leader);
}

TEST(StressFamilies, WithoutTheRateBoundCurvatureStepsOverOneMetre) {
  RandomRoadSpec spec;
  const VehicleParams car;
  spec.rate_bound = false;
  const std::vector<RoadPiece> stepped = random_road_pieces(spec, car, 1, 0);
  spec.rate_bound = true;
  const std::vector<RoadPiece> bounded = random_road_pieces(spec, car, 1, 0);
  int clothoids = 0;
  for (std::size_t i = 1; i < stepped.size(); i += 2) {
    EXPECT_DOUBLE_EQ(stepped[i].length, 1.0);
    EXPECT_DOUBLE_EQ(stepped[i].kappa_end, bounded[i].kappa_end);  // the same targets
    clothoids += bounded[i].length > 1.0;
  }
  EXPECT_GT(clothoids, 0);
  StressSetup setup = short_roads();
  setup.road.rate_bound = false;
  for (int road = 0; road < 2; ++road) expect_safe(run(setup, road, "no rate bound"));
}

TEST(StressFamilies, StartAtSpeed) {
  StressSetup setup = short_roads();
  setup.road.straight_start_m = 30.0;  // room to brake for the first bend
  setup.start_v = 5.0;
  for (int road = 0; road < 2; ++road) {
    const StressOutcome o = run(setup, road, "start at 5 m/s");
    EXPECT_TRUE(o.start_feasible);
    expect_safe(o);
  }
}

TEST(StressFamilies, HighSpeedLimitOnGentleRoads) {
  StressSetup setup = short_roads();
  setup.road.kappa_max = 0.005;  // the Z_DD bound near 22 m/s
  setup.road.speed_limit = 22.2;
  setup.road.length_m = 200.0;
  setup.start_v = 15.0;
  setup.road.straight_start_m = 60.0;
  const StressOutcome o = run(setup, 0, "22.2 m/s");
  expect_safe(o);
  EXPECT_GT(o.mean_speed_mps, 8.0);  // the default roads (kmax 0.05) cap the speed near 5.4 m/s
}

TEST(StressFamilies, LongHorizons) {
  for (const double horizon : {9.0, 14.0}) {
    const StressSetup setup = short_roads(horizon);
    expect_safe(run(setup, 0, horizon == 9.0 ? "9 s" : "14 s"));
  }
}

TEST(StressFamilies, AdversarialLeader) {
  StressSetup setup = short_roads();
  setup.road.length_m = 120.0;
  setup.leader = true;
  for (int road = 0; road < 2; ++road) {
    const StressOutcome o = run(setup, road, "leader");
    EXPECT_TRUE(o.leader);
    expect_safe(o);
    EXPECT_GT(o.min_gap_m, 0.5 * setup.leader_spec.standstill_gap_m);
  }
  // The same road and leader each time: reproducible.
  const ScriptedLeaderSpec a = random_leader(setup.leader_spec, 5.0, 0.0, 1.0, 1, 3);
  const ScriptedLeaderSpec b = random_leader(setup.leader_spec, 5.0, 0.0, 1.0, 1, 3);
  EXPECT_EQ(to_json(a), to_json(b));
  EXPECT_LE(a.brakings.back().decel_mps2, setup.leader_spec.worst_decel_mps2);
}
