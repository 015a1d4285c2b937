// The falsifier's findings against dd-envelope, replayed (tests/sim/cases/, the worst
// cases of `advroad falsify` at 9 s, docs/falsify.md): each left the road before
// mpc.envelope.inner_from_s bound the long horizon's inner nodes by the envelope
// (inner_brake_from_s, when on, caps their braking as well). With the configuration's
// bounds each stays on the road.
// Without them the leader case still departs; the road case's start is now refused
// instead (the cold start brakes under V since the bound came in, and from there,
// without the bounds, the first solve does not converge).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "model/vehicle.hpp"
#include "mpc/mpc_config.hpp"
#include "sim/falsify_case.hpp"
#include "sim/plant.hpp"

using namespace advroad;

namespace {

// The case with the configuration's inner-node bounds, or with both off (the version
// the falsifier found it against).
FalsifyOutcome replay(const std::string& name, bool inner_bounds) {
  FalsifyCase c = read_falsify_case(std::string(ADVROAD_SOURCE_DIR) + "/tests/sim/cases/" + name);
  c.mpc_file = default_mpc_file();
  c.vehicle_file = default_vehicle_file();
  c.plant_file = default_plant_file();
  FalsifyContext context = load_falsify_context(c);
  if (!inner_bounds) context.mpc.envelope.inner_from_s = context.mpc.envelope.inner_brake_from_s = 0.0;
  const EnvelopeConfig& env = context.mpc.envelope;
  const FalsifyOutcome o = replay_falsify_case(c, context).outcome;
  std::printf("%s, inner_from_s %.1f s, inner_brake_from_s %.1f s: %s, min edge margin %+.3f m, min gap %.3f m, "
              "fallback %d, fail-safe %d\n",
              name.c_str(), env.inner_from_s, env.inner_brake_from_s, o.end.c_str(), o.min_edge_margin_m, o.min_gap_m,
              o.fallback_steps, o.failsafe_steps);
  return o;
}

void expect_fixed(const std::string& name, bool departs_without_bound) {
  const FalsifyOutcome fixed = replay(name, true);
  EXPECT_TRUE(fixed.start_feasible) << name;
  EXPECT_EQ(fixed.road_departures, 0) << name;
  EXPECT_GT(fixed.min_edge_margin_m, 0.1) << name;
  EXPECT_EQ(fixed.collisions, 0) << name;
  EXPECT_EQ(fixed.failsafe_steps, 0) << name;
  EXPECT_EQ(fixed.terminal_relaxed_steps, 0) << name;
  if (!departs_without_bound) return;
  const FalsifyOutcome before = replay(name, false);
  EXPECT_TRUE(before.start_feasible) << name;
  EXPECT_EQ(before.road_departures, 1) << name;
}

// Road space: a slalom of +-0.05 1/m after a run-up at 9.6 m/s; the 9 s plan crossed it at
// 10.8 m/s, cutting across the lane, and left it by 6 cm.
TEST(FalsifyFindings, RoadSlalomAt9sStaysOnTheRoad) { expect_fixed("road-dd-envelope-9s.json", false); }

// Leader space: a car ahead braking four times; the 9 s plan left the road by 1.2 cm
// about 10 s in, 70 m behind the leader.
TEST(FalsifyFindings, LeaderBrakingAt9sStaysOnTheRoad) { expect_fixed("leader-dd-envelope-9s.json", true); }

}  // namespace
