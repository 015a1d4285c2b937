// Replays of the backup manoeuvre alone on the dynamic plant (issue 16 item 3): every
// solve fails from the first step, so the fallback drives the whole run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mpc/admissible.hpp"
#include "mpc/controller.hpp"
#include "sim/closed_loop.hpp"

using namespace advroad;

namespace {

// Replays of the backup alone (every solve fails from the first step) in a bend taken
// at about 98 % of a_max (R = 298 m, 21-22 m/s; the planning margin's speed is
// 20.7 m/s), the dynamic plant started in steady cornering with its heading pointing
// out of the bend: the state in which the country road's long-horizon run once lost
// a solve and left the road. In the clothoid entry the backup gives the correction
// U(v) first (backup_tracker.hpp) and keeps the car in the lane; in the bend itself at
// mu = 0 it holds the lane. The limit of any backup, asserted as such: the same outward
// heading once the curvature is past about two thirds of the bend's, where holding the
// bend takes nearly all of U(v) and leaves the correction too little lateral room, so
// the car leaves the lane (the MPC at 2 s, started there and solving normally, leaves
// it too); its inputs stay finite and admissible all the same. Should a change of the
// backup keep one of these in the lane, move it to the kept list.
struct Replay {
  double start_s, v, mu;
};

struct ReplayResult {
  double min_edge_margin = 1e9, v_end = 0.0;
  int departures = 0;
};

ReplayResult replay(const Road& road, const Replay& c, double end_s) {
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = parse_terminal("dd-adaptive");
  config.horizon_s = 2.0;
  const VehicleParams car;
  MpcController mpc(config, car);
  mpc.set_fault_injection({0, 1000000, 0});
  const PlantParams params = load_plant(default_plant_file());
  const double steering = std::atan(car.wheelbase * road.curvature(c.start_s).kappa);
  Plant plant(params, Plant::state_from_rear_axle_pose(road.to_global(c.start_s, 0.0, c.mu), c.v, params, steering));
  ClosedLoop loop(mpc, plant, car, config.ts);
  ReplayResult out;
  while (loop.time() < 25.0) {
    const StepRecord rec = loop.step(road);
    EXPECT_NE(rec.fallback, Fallback::none);
    EXPECT_TRUE(is_admissible({rec.delta, rec.a}, rec.v, car, 1e-9));
    out.min_edge_margin = std::min(out.min_edge_margin, rec.edge_margin);
    out.departures += rec.edge_margin < 0.0;
    out.v_end = rec.v;
    if (rec.s > end_s) break;
  }
  return out;
}

TEST(FallbackReplay, OutwardHeadingInABendTakenNearTheLimit) {
  const LaneWidths lane{1.5, 1.5};
  const double R = 298.0, limit = 22.22;
  const RoadPiece pieces[] = {RoadPiece::straight(40, limit, lane), RoadPiece::clothoid(15, 0.0, 1.0 / R, limit, lane),
                              RoadPiece::arc(300, 1.0 / R, limit, lane), RoadPiece::straight(50, limit, lane)};
  const Road road = Road::from_pieces({0, 0, 0}, pieces);
  const double end_s = 40 + 15 + 290;
  const Replay kept[] = {{42, 21.0, 0.0},    {42, 21.0, -0.01},  {42, 21.0, -0.016}, {42, 21.5, 0.0},
                         {42, 21.5, -0.01},  {42, 21.5, -0.016}, {60, 21.0, 0.0},    {60, 21.5, 0.0},
                         {60, 22.0, 0.0}};
  const Replay beyond[] = {{50, 21.5, -0.016}, {60, 21.5, -0.01}};
  for (const Replay& c : kept) {
    const ReplayResult r = replay(road, c, end_s);
    std::printf("s0 %.0f m, v %.1f m/s, mu %+.3f rad: min edge margin %+.3f m, departures %d, v %.2f m/s at the end\n",
                c.start_s, c.v, c.mu, r.min_edge_margin, r.departures, r.v_end);
    EXPECT_EQ(r.departures, 0) << c.start_s << " " << c.v << " " << c.mu;
    EXPECT_GT(r.min_edge_margin, 0.0) << c.start_s << " " << c.v << " " << c.mu;
    EXPECT_LT(r.v_end, c.v);
  }
  for (const Replay& c : beyond) {
    const ReplayResult r = replay(road, c, end_s);
    std::printf("(beyond U(v)) s0 %.0f m, v %.1f m/s, mu %+.3f rad: min edge margin %+.3f m, departures %d\n",
                c.start_s, c.v, c.mu, r.min_edge_margin, r.departures);
    EXPECT_GT(r.departures, 0) << c.start_s << " " << c.v << " " << c.mu << ": recovered, move it to the kept list";
  }
}

}  // namespace
