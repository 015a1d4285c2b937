// The closed loop on the dynamic plant, on synthetic roads with the paper's
// situations (SPEC section 7, short horizon): what each terminal set does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mpc/controller.hpp"
#include "sim/closed_loop.hpp"
#include "sim/metric_schema.hpp"

using namespace advroad;

namespace {

constexpr double kLimit = 13.89;  // 50 km/h

// A long straight to build up speed, then a sharp bend (R = 20 m, kmax = 0.05)
// that starts well beyond what a 2 s horizon sees at the speed limit.
Road sharp_bend_road() {
  const RoadPiece pieces[] = {RoadPiece::straight(160, kLimit), RoadPiece::arc(20 * M_PI / 2, 1.0 / 20, kLimit),
                              RoadPiece::straight(60, kLimit)};
  return Road::from_pieces({0, 0, 0}, pieces);
}

Road straight_road(double length) {
  const RoadPiece pieces[] = {RoadPiece::straight(length, kLimit)};
  return Road::from_pieces({0, 0, 0}, pieces);
}

// The closed loop with this MPC configuration and config/plant.yaml, the car starting
// at s = 1 m on the centre line.
RunResult run_on(const Road& road, const MpcConfig& config, ClosedLoopOptions options) {
  const VehicleParams car;
  MpcController mpc(config, car);
  const PlantParams params = load_plant(default_plant_file());
  Plant plant(params, Plant::state_from_centre_pose(road.pose(0), 0.0, params));
  options.start_s = 1.0;
  return run_closed_loop(road, mpc, plant, car, options);
}

RunResult drive(const Road& road, const std::string& terminal, double horizon_s, double time_limit = 90.0) {
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = parse_terminal(terminal);
  config.horizon_s = horizon_s;
  ClosedLoopOptions options;
  options.time_limit_s = time_limit;
  RunResult run = run_on(road, config, options);
  const RunMetrics& m = run.metrics;
  std::printf("%-14s %.0f s: %s, v max %.2f m/s, departures %d, min margin %.3f m, fallbacks %d (fail-safe %d), solve %.2f ms\n",
              terminal.c_str(), horizon_s, outcome_name(run.end).c_str(), m.v_max_mps, m.road_departures, m.min_edge_margin_m,
              m.fallback_steps, m.failsafe_steps, 1e3 * m.solve_time_mean_s);
  return run;
}

}  // namespace

TEST(ClosedLoop, StraightRoadReachesTheSpeedLimitOnTheCentreLine) {
  const RunResult run = drive(straight_road(250), "dd-adaptive", 2.0);
  EXPECT_TRUE(run.metrics.completed);
  EXPECT_GT(run.metrics.v_max_mps, 0.95 * kLimit);
  EXPECT_LE(run.metrics.v_max_mps, kLimit * 1.01);
  EXPECT_LT(run.metrics.max_abs_d_m, 0.01);
  EXPECT_EQ(run.metrics.fallback_steps, 0);
}

TEST(ClosedLoop, NoTerminalSetAtShortHorizonRunsOffBeforeTheSharpBend) {
  const RunResult run = drive(sharp_bend_road(), "none", 2.0);
  EXPECT_TRUE(run.metrics.road_departures > 0 || !run.metrics.completed || run.metrics.failsafe_steps > 0);
}

TEST(ClosedLoop, AdaptiveDiscriminatingDomainBrakesInTime) {
  const RunResult run = drive(sharp_bend_road(), "dd-adaptive", 2.0);
  EXPECT_TRUE(run.metrics.completed);
  EXPECT_EQ(run.metrics.road_departures, 0);
  EXPECT_EQ(run.metrics.failsafe_steps, 0);
  EXPECT_GT(run.metrics.min_edge_margin_m, 0.0);
  EXPECT_GT(run.metrics.v_max_mps, 0.9 * kLimit);  // not held back on the straight
  EXPECT_LE(run.metrics.lat_acc_max, 1.6 * 1.25);  // the plant's lateral acceleration stays near a_max
}

TEST(ClosedLoop, ZeroTerminalVelocityAtTwoSecondsTopsOutNearAmaxTimesHorizon) {
  const RunResult run = drive(straight_road(120), "zero-velocity", 2.0, 60.0);
  // v_{N+1} = 0 within 2 s allows at most 3.2 m/s now at 1.6 m/s^2, 2.88 m/s with the
  // planning margin (planning_accel_fraction 0.9 of config/mpc.yaml).
  EXPECT_GT(run.metrics.v_max_mps, 2.3);
  EXPECT_LT(run.metrics.v_max_mps, 2.88 + 0.1);
  EXPECT_EQ(run.metrics.road_departures, 0);
}

TEST(ClosedLoop, FixedKmaxHoldsTheTightestBendsSpeedEverywhere) {
  const RunResult run = drive(sharp_bend_road(), "dd-fixed", 2.0);
  // kmax = 0.05 for the whole road: the terminal speed is held to sqrt(a_max / kmax)
  // = 5.66 m/s even on the straight, so the car never goes faster than it can brake
  // to that within the horizon: 5.66 + a_max * 2 s = 8.86 m/s (the paper: ~8 m/s).
  const double steady = std::sqrt(1.6 / 0.05);
  EXPECT_TRUE(run.metrics.completed);
  EXPECT_EQ(run.metrics.road_departures, 0);
  EXPECT_GT(run.metrics.v_max_mps, steady);
  EXPECT_LT(run.metrics.v_max_mps, steady + 1.6 * 2.0);
}

// The country road's tight turn (s = 1516 to 1590 m): from a straight, a bend whose
// entry (R = 49.3 m) sets kmax, then 80 m at R = 51.5 m. The margin solve fails at
// the entry and the car is then above the margin's speed there, sqrt(0.9 a_max R) =
// 8.61 m/s. Its full-a_max plans' recovery bounds (recovery_brake_fraction) bring it
// back under that speed; without them each plan postpones its braking to the
// horizon's end and the car holds about 8.98 m/s at the full a_max through the bend.
double speed_late_in_long_bend(double recovery_brake_fraction, RunResult* out = nullptr) {
  const RoadPiece pieces[] = {RoadPiece::straight(60.0, 22.22), RoadPiece::arc(12.0, 1.0 / 49.3, 11.11),
                              RoadPiece::arc(80.0, 1.0 / 51.5, 11.11), RoadPiece::straight(40, kLimit)};
  const Road road = Road::from_pieces({0, 0, 0}, pieces);
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.recovery_brake_fraction = recovery_brake_fraction;
  ClosedLoopOptions options;
  options.start_v = 10.8;
  options.end_s = 160.0;
  RunResult run = run_on(road, config, options);
  double v_late = 0.0;  // highest speed over s = 100 to 135 m (the bend ends at 152 m)
  for (const StepRecord& r : run.records)
    if (r.s > 100.0 && r.s < 135.0) v_late = std::max(v_late, r.v);
  std::printf(
      "recovery_brake_fraction %.2f: v max over s = 100 to 135 m %.3f m/s, full-a_max steps %d, fallbacks %d, "
      "departures %d\n",
      recovery_brake_fraction, v_late, run.metrics.full_accel_steps, run.metrics.fallback_steps,
      run.metrics.road_departures);
  if (out) *out = std::move(run);
  return v_late;
}

TEST(ClosedLoop, FullAccelerationPlansBrakeBackInsideThePlanningMargin) {
  RunResult run;
  const double margin_speed = std::sqrt(0.9 * 1.6 * 51.5);
  EXPECT_LT(speed_late_in_long_bend(0.2, &run), margin_speed + 0.05);
  EXPECT_TRUE(run.metrics.completed);
  EXPECT_EQ(run.metrics.road_departures, 0);
  EXPECT_EQ(run.metrics.fallback_steps, 0);
  // The margin is given up at the entry, and metrics.json says how often.
  EXPECT_GT(run.metrics.full_accel_steps, 0);
  EXPECT_EQ(to_json(run.metrics).at("full_accel_steps"), run.metrics.full_accel_steps);
  // Without the recovery bounds the car stays above the margin's speed, on full-a_max
  // plans for longer.
  RunResult without;
  EXPECT_GT(speed_late_in_long_bend(0.0, &without), margin_speed + 0.2);
  EXPECT_GT(without.metrics.full_accel_steps, run.metrics.full_accel_steps);
}

// nndk-adaptive on a road whose lane narrows (half-width 1.5 m, then 60 m at 1.15 m,
// narrower than the network's trained lane of 1.25 m): while the narrow stretch is in
// Algorithm 1's window the step uses Z_DD with reason narrower-lane, in log.csv's
// column and counted in metrics.json; elsewhere the network, with d_{N+1} inside the
// trained lane.
TEST(ClosedLoop, NndkUsesZddWhereTheLaneIsNarrowerThanTrainedAndCountsIt) {
  const std::string model = std::string(ADVROAD_SOURCE_DIR) + "/models/nndk_elu_3x16.json";
  constexpr double kNarrowBegin = 250.0, kNarrowEnd = 310.0;
  const RoadPiece pieces[] = {RoadPiece::straight(kNarrowBegin, kLimit, {1.5, 1.5}),
                              RoadPiece::straight(kNarrowEnd - kNarrowBegin, kLimit, {1.15, 1.15}),
                              RoadPiece::straight(250, kLimit, {1.5, 1.5})};
  const Road road = Road::from_pieces({0, 0, 0}, pieces);
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = TerminalVariant::nndk_adaptive;
  config.horizon_s = 2.0;
  config.nndk.network_file = model;
  ClosedLoopOptions options;
  options.time_limit_s = 90.0;
  const RunResult run = run_on(road, config, options);
  int narrower = 0, network = 0, other = 0;
  for (const StepRecord& r : run.records) {
    if (r.fallback != Fallback::none) continue;
    if (r.network_fallback == "narrower-lane") {
      ++narrower;
      EXPECT_LT(r.s, kNarrowEnd) << "t " << r.t;  // the window starts at the plan's end, ahead of the car
    } else if (r.network_fallback == "none") {
      ++network;
    } else {
      ++other;
    }
  }
  std::printf("nndk-adaptive, narrowing lane: %d network steps, %d Z_DD (narrower lane), %d Z_DD (other), %d fallbacks\n",
              network, narrower, other, run.metrics.fallback_steps);
  EXPECT_TRUE(run.metrics.completed);
  EXPECT_EQ(run.metrics.road_departures, 0);
  EXPECT_GT(narrower, 20);
  EXPECT_GT(network, 100);
  EXPECT_EQ(run.metrics.network_fallback_steps, narrower + other);
  EXPECT_EQ(to_json(run.metrics).at("network_fallback_steps"), narrower + other);
}

// Ipopt made to fail (iteration limit 0) for 60 steps on the straight before the
// sharp bend: the controller follows the backup manoeuvre for all 60 (counted as
// plan-backup for N = 40 steps, then as fail-safe for 20); afterwards it solves again and still takes the bend. The
// car never leaves the lane, and the metrics (and their JSON) count every fallback.
TEST(ClosedLoop, InjectedSolverFailuresAreCaughtByTheFallbackChainAndCounted) {
  const Road road = sharp_bend_road();
  MpcConfig config = load_mpc_config(default_mpc_file());
  config.terminal = TerminalVariant::dd_adaptive;
  config.horizon_s = 2.0;
  const VehicleParams car;
  MpcController mpc(config, car);
  const int N = mpc.horizon_steps();
  constexpr int kFirst = 100, kLast = 159;  // t = 5.0 to 8.0 s, accelerating on the straight
  mpc.set_fault_injection({kFirst, kLast, 0});
  const PlantParams params = load_plant(default_plant_file());
  Plant plant(params, Plant::state_from_centre_pose(road.pose(0), 0.0, params));
  ClosedLoopOptions options;
  options.start_s = 1.0;
  options.time_limit_s = 90.0;
  const RunResult run = run_closed_loop(road, mpc, plant, car, options);

  int step = 0;
  for (const StepRecord& r : run.records) {
    if (step >= kFirst && step <= kLast) {
      EXPECT_EQ(r.fallback, step - kFirst < N ? Fallback::plan_backup : Fallback::failsafe) << "step " << step;
      EXPECT_EQ(r.status.rfind("fallback", 0), 0u) << "step " << step << ": " << r.status;
    } else {
      EXPECT_EQ(r.fallback, Fallback::none) << "step " << step;
    }
    ++step;
  }
  const int injected = kLast - kFirst + 1;
  EXPECT_TRUE(run.metrics.completed);
  EXPECT_EQ(run.metrics.road_departures, 0);
  EXPECT_GT(run.metrics.min_edge_margin_m, 0.0);
  EXPECT_EQ(run.metrics.fallback_steps, injected);
  EXPECT_EQ(run.metrics.failsafe_steps, injected - N);
  EXPECT_EQ(run.metrics.plan_backup_steps, N);
  const nlohmann::json json = to_json(run.metrics);
  EXPECT_EQ(json.at(metric_key::fallback_steps), injected);
  EXPECT_EQ(json.at(metric_key::failsafe_steps), injected - N);
  EXPECT_EQ(json.at(metric_key::plan_backup_steps), N);
  EXPECT_EQ(json.at(metric_key::road_departures), 0);
  EXPECT_FALSE(json.contains("infeasible_solves"));  // retired: it always equalled fallback_steps
  EXPECT_EQ(mpc.counters().plan_backup(), N);
  EXPECT_EQ(mpc.counters().failsafe, injected - N);
}

// stop_at_departure ends the run at the first step with a corner outside the lane:
// here the first, the car starting with its left corners over the lane edge.
TEST(ClosedLoop, StopAtDepartureEndsAtTheFirstDeparture) {
  const Road road = straight_road(100);
  const VehicleParams car;
  const double d_over_edge = road.widths(1.0).left - car.width / 2 + 0.2;
  for (bool stop : {true, false}) {
    MpcConfig config = load_mpc_config(default_mpc_file());
    config.horizon_s = 2.0;
    MpcController mpc(config, car);
    const PlantParams params = load_plant(default_plant_file());
    Plant plant(params, Plant::state_from_centre_pose(road.pose(0), 0.0, params));
    ClosedLoopOptions options;
    options.start_s = 1.0;
    options.start_d = d_over_edge;
    options.time_limit_s = stop ? 10.0 : 0.2;  // without the stop: a few steps (each a failing solve)
    options.stop_at_departure = stop;
    const RunResult run = run_closed_loop(road, mpc, plant, car, options);
    ASSERT_FALSE(run.records.empty());
    EXPECT_LT(run.records.front().edge_margin, 0.0);
    if (stop) {
      EXPECT_EQ(run.end, RunOutcome::road_departure) << outcome_name(run.end);
      EXPECT_EQ(outcome_name(run.end), "road_departure");
      EXPECT_EQ(run.records.size(), 1u);
      EXPECT_EQ(run.metrics.road_departures, 1);
      EXPECT_FALSE(run.metrics.completed);
    } else {
      EXPECT_NE(run.end, RunOutcome::road_departure);
      EXPECT_GT(run.records.size(), 1u);
    }
  }
}

// At the limit 5 m before the sharp bend no plan brakes to the bend's speed in time:
// the first solve is not accepted, the start lies outside the feasible set. With
// stop_at_infeasible_start the run ends there, after that one step.
TEST(ClosedLoop, StopAtInfeasibleStartEndsAfterTheFirstStep) {
  const Road road = sharp_bend_road();
  const VehicleParams car;
  for (bool stop : {true, false}) {
    MpcConfig config = load_mpc_config(default_mpc_file());
    config.terminal = parse_terminal("dd-envelope");
    config.horizon_s = 2.0;
    MpcController mpc(config, car);
    Plant plant(load_plant(default_plant_file()));
    ClosedLoopOptions options;
    options.start_s = 155.0;
    options.start_v = kLimit;
    options.time_limit_s = stop ? 10.0 : 0.1;
    options.stop_at_infeasible_start = stop;
    const RunResult run = run_closed_loop(road, mpc, plant, car, options);
    ASSERT_FALSE(run.records.empty());
    EXPECT_FALSE(accepted_with_terminal_set(run.records.front()));
    if (stop) {
      EXPECT_EQ(run.end, RunOutcome::start_infeasible) << outcome_name(run.end);
      EXPECT_EQ(outcome_name(run.end), "start_infeasible");
      EXPECT_EQ(run.records.size(), 1u);
      EXPECT_FALSE(run.metrics.completed);
    } else {
      EXPECT_EQ(run.end, RunOutcome::time_limit) << outcome_name(run.end);
      EXPECT_EQ(run.records.size(), 2u);
    }
  }
}
