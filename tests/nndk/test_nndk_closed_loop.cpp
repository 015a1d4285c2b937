// Issue #5's closed-loop check: on a synthetic road at the 2 s horizon,
// nndk-adaptive (the committed network) completes without leaving the road and
// drives nearly the speed profile of dd-adaptive; the solve-time cost is reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mpc/controller.hpp"
#include "sim/closed_loop.hpp"

using namespace advroad;

namespace {

constexpr double kLimit = 13.89;  // 50 km/h

// Bends of the curvatures the network was trained on (0.001 ... 0.1): a sweeping
// R = 200 m, a medium R = 60 m and a tight R = 25 m one, with straights between
// them long enough to reach the limit.
Road mixed_bends_road() {
  const RoadPiece pieces[] = {
      RoadPiece::straight(100, kLimit),         RoadPiece::arc(200 * M_PI / 4, 1.0 / 200, kLimit),
      RoadPiece::straight(80, kLimit),          RoadPiece::arc(60 * M_PI / 2, -1.0 / 60, kLimit),
      RoadPiece::straight(100, kLimit),         RoadPiece::arc(25 * M_PI / 2, 1.0 / 25, kLimit),
      RoadPiece::straight(80, kLimit)};
  return Road::from_pieces({0, 0, 0}, pieces);
}

RunResult drive(const Road& road, TerminalVariant terminal) {
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = terminal;
  config.horizon_s = 2.0;
  config.nndk.network_file = std::string(ADVROAD_SOURCE_DIR) + "/models/nndk_elu_3x16.json";
  const VehicleParams car;
  MpcController mpc(config, car);
  const PlantParams params = load_plant(default_plant_file());
  Plant plant(params, Plant::state_from_centre_pose(road.pose(0), 0.0, params));
  ClosedLoopOptions options;
  options.start_s = 1.0;
  options.time_limit_s = 150.0;
  return run_closed_loop(road, mpc, plant, car, options);
}

// Speed of a run at arc length s (linear between the logged steps).
double speed_at(const std::vector<StepRecord>& records, double s) {
  auto it = std::lower_bound(records.begin(), records.end(), s, [](const StepRecord& r, double x) { return r.s < x; });
  if (it == records.begin()) return it->v;
  if (it == records.end()) return records.back().v;
  const StepRecord& b = *it;
  const StepRecord& a = *(it - 1);
  const double w = b.s > a.s ? (s - a.s) / (b.s - a.s) : 0.0;
  return a.v + w * (b.v - a.v);
}

}  // namespace

TEST(NndkClosedLoop, CompletesOnTheRoadWithTheSpeedProfileOfTheAnalyticalDomain) {
  const Road road = mixed_bends_road();
  const RunResult dd = drive(road, TerminalVariant::dd_adaptive);
  const RunResult nn = drive(road, TerminalVariant::nndk_adaptive);

  for (const RunResult* run : {&dd, &nn}) {
    EXPECT_TRUE(run->metrics.completed) << outcome_name(run->end);
    EXPECT_EQ(run->metrics.road_departures, 0);
    EXPECT_EQ(run->metrics.failsafe_steps, 0);
    EXPECT_GT(run->metrics.min_edge_margin_m, 0.0);
  }

  // Mean |v_nn(s) - v_dd(s)| over the road, sampled every metre.
  const double s_end = std::min(dd.records.back().s, nn.records.back().s);
  double sum = 0.0, sum_dd = 0.0;
  int n = 0;
  for (double s = 2.0; s < s_end; s += 1.0, ++n) {
    sum += std::abs(speed_at(nn.records, s) - speed_at(dd.records, s));
    sum_dd += speed_at(dd.records, s);
  }
  ASSERT_GT(n, 400);
  const double mean_diff = sum / n, mean_dd = sum_dd / n;
  std::printf("mean speed: dd-adaptive %.2f m/s; mean |v_nndk - v_dd| %.3f m/s (%.1f %%); v max dd %.2f, nndk %.2f m/s\n",
              mean_dd, mean_diff, 100 * mean_diff / mean_dd, dd.metrics.v_max_mps, nn.metrics.v_max_mps);
  std::printf("mean solve time: dd-adaptive %.2f ms, nndk-adaptive %.2f ms (x%.2f; paper 2 s: city 36.8 -> 54.5 ms, "
              "country 42.8 -> 50.6 ms); fallback steps dd %d, nndk %d\n",
              1e3 * dd.metrics.solve_time_mean_s, 1e3 * nn.metrics.solve_time_mean_s,
              nn.metrics.solve_time_mean_s / dd.metrics.solve_time_mean_s, dd.metrics.fallback_steps, nn.metrics.fallback_steps);
  // The network is a learned inner approximation of the kernel, which is larger than
  // Z_DD: close to dd-adaptive's profile, within 10 % on average.
  EXPECT_LT(mean_diff, 0.10 * mean_dd);
}
