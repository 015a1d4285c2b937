// The fault-injection sweep of the fallback (issue 16 item 3) on the dynamic plant:
// a bend entered at the terminal set's speed, the solver made to fail for 1 to N + 20
// steps started before the bend, at its entry and in its middle. Every fallback step
// follows the backup manoeuvre (mpc/backup_tracker.hpp) from the measured state; the
// car must stay on the road with finite, admissible inputs, and slow down.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mpc/admissible.hpp"
#include "mpc/controller.hpp"
#include "sim/closed_loop.hpp"

using namespace advroad;

namespace {

constexpr double kLimit = 13.89;  // 50 km/h, well above the bend's speed
constexpr double kStraight = 150.0, kRadius = 30.0;
const double kArc = kRadius * M_PI / 2;

Road bend_road() {
  const RoadPiece pieces[] = {RoadPiece::straight(kStraight, kLimit), RoadPiece::arc(kArc, 1.0 / kRadius, kLimit),
                              RoadPiece::straight(80, kLimit)};
  return Road::from_pieces({0, 0, 0}, pieces);
}

RunResult run(const Road& road, const std::string& terminal, const FaultInjection& fault) {
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = parse_terminal(terminal);
  config.horizon_s = 2.0;
  const VehicleParams car;
  MpcController mpc(config, car);
  mpc.set_fault_injection(fault);
  const PlantParams params = load_plant(default_plant_file());
  Plant plant(params, Plant::state_from_centre_pose(road.pose(0), 0.0, params));
  ClosedLoopOptions options;
  options.start_s = 1.0;
  options.end_s = kStraight + kArc + 50.0;
  options.time_limit_s = 80.0;
  return run_closed_loop(road, mpc, plant, car, options);
}

int first_step_at(const std::vector<StepRecord>& records, double s) {
  for (std::size_t i = 0; i < records.size(); ++i)
    if (records[i].s >= s) return static_cast<int>(i);
  return -1;
}

class FallbackSweep : public ::testing::TestWithParam<std::string> {};

TEST_P(FallbackSweep, TheBackupKeepsTheCarOnTheRoadAndSlowsItDown) {
  const std::string terminal = GetParam();
  const Road road = bend_road();
  const VehicleParams car;
  const RunResult nominal = run(road, terminal, {});
  ASSERT_TRUE(nominal.metrics.completed);
  const int N = 40;
  const struct {
    const char* name;
    int step;
  } starts[] = {{"25 m before the bend", first_step_at(nominal.records, kStraight - 25.0)},
                {"at the entry", first_step_at(nominal.records, kStraight)},
                {"mid-bend", first_step_at(nominal.records, kStraight + kArc / 2)}};
  const double v_entry = nominal.records[starts[1].step].v;
  double kmax_used = 0.0;
  for (const StepRecord& rec : nominal.records) kmax_used = std::max(kmax_used, rec.kmax_used);
  std::printf("%s: nominal run enters the bend (R = %.0f m, planning-margin speed %.2f m/s) at %.2f m/s, "
              "min edge margin %.3f m, fallbacks %d, largest kmax_used %.4f\n",
              terminal.c_str(), kRadius, std::sqrt(0.9 * 1.6 * kRadius), v_entry, nominal.metrics.min_edge_margin_m,
              nominal.metrics.fallback_steps, kmax_used);
  EXPECT_GT(v_entry, 0.9 * std::sqrt(0.9 * 1.6 * kRadius));  // entered at about the terminal set's speed
  for (const auto& start : starts) {
    ASSERT_GE(start.step, 0) << start.name;
    for (int length : {1, 2, 5, N, N + 20}) {
      const int last = start.step + length - 1;
      const RunResult r = run(road, terminal, {start.step, last, 0});
      const std::string what = terminal + ", " + std::to_string(length) + " failed solves " + start.name;
      ASSERT_GT(static_cast<int>(r.records.size()), last + 1) << what;
      double min_margin_window = 1e9;
      int fallbacks_in_window = 0;
      for (std::size_t i = 0; i < r.records.size(); ++i) {
        const StepRecord& rec = r.records[i];
        const Input<double> u{rec.delta, rec.a};
        ASSERT_TRUE(std::isfinite(u.delta) && std::isfinite(u.a)) << what << ", step " << i;
        EXPECT_TRUE(is_admissible(u, rec.v, car, 1e-9)) << what << ", step " << i;
        const int step = static_cast<int>(i);
        if (step < start.step || step > last) continue;
        EXPECT_NE(rec.fallback, Fallback::none) << what << ", step " << i;
        fallbacks_in_window += rec.fallback != Fallback::none;
        min_margin_window = std::min(min_margin_window, rec.edge_margin);
        if (rec.v > 0.1) EXPECT_LT(rec.a, 0.0) << what << ", step " << i << ": the backup brakes";
      }
      const double v_start = r.records[start.step].v, v_after = r.records[last + 1].v;
      std::printf("  %-2d failed solves %-20s: v %.2f -> %.2f m/s, min edge margin %.3f m (in the window %.3f), "
                  "fallbacks %d (fail-safe %d), %s\n",
                  length, start.name, v_start, v_after, r.metrics.min_edge_margin_m, min_margin_window,
                  r.metrics.fallback_steps, r.metrics.failsafe_steps, outcome_name(r.end).c_str());
      EXPECT_EQ(fallbacks_in_window, length) << what;
      EXPECT_EQ(r.metrics.road_departures, 0) << what;
      EXPECT_GT(r.metrics.min_edge_margin_m, 0.0) << what;
      EXPECT_LT(v_after, v_start) << what << ": it slows down";
      EXPECT_TRUE(r.metrics.completed) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Terminals, FallbackSweep, ::testing::Values("dd-envelope", "dd-adaptive"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace

namespace {

// Replays of the backup alone (every solve fails from the first step) in a bend taken
// at about 98 % of a_max (R = 298 m, 21-22 m/s; the planning margin's speed is
// 20.7 m/s), the dynamic plant started in steady cornering with its heading pointing
// out of the bend: the state in which the country road's long-horizon run once lost
// a solve and left the road. In the clothoid entry the backup gives the correction
// U(v) first (backup_tracker.hpp) and keeps the car in the lane; in the bend itself at
// mu = 0 it holds the lane. Printed beside them, not asserted: the same outward heading
// once the curvature is past about two thirds of the bend's, where U(v) leaves the
// correction too little lateral room and the car leaves the lane (the MPC at 2 s,
// started there and solving normally, leaves it too).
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
  }
}

}  // namespace
