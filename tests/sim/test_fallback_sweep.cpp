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
        if (rec.v > 0.1) {
          EXPECT_LT(rec.a, 0.0) << what << ", step " << i << ": the backup brakes";
        }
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
