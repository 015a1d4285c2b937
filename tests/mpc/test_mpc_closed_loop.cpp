// Closed-loop behaviour of the MPC with the kinematic model as plant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "model/error.hpp"
#include "model/curvilinear.hpp"
#include "model/road_constraint.hpp"
#include "mpc/admissible.hpp"
#include "mpc/backup_tracker.hpp"
#include "mpc/controller.hpp"
#include "mpc/fallback_policy.hpp"
#include "mpc/terminal_function.hpp"
#include "mpc_test_support.hpp"
#include "safeset/discriminating_domain.hpp"

namespace advroad {
namespace {

using mpc_test::kinematic_plant;
using mpc_test::SegmentRoad;

MpcConfig short_horizon(TerminalVariant variant) {
  MpcConfig config;
  config.horizon_s = 2.0;
  config.terminal = variant;
  return config;
}

struct LoopStats {
  double v_max = 0, v_final = 0, d_abs_max = 0, min_edge_margin = 1e9;
  int fallbacks = 0, solved = 0, steps = 0;
};

// Runs the loop; `check` sees every step's result and the state it was computed from.
template <typename Check>
LoopStats run_loop(MpcController& controller, const RoadView& road, PathState<double> x, int steps, Check check,
                   double stop_at_s = 1e18) {
  const VehicleParams car;
  Input<double> last{0.0, 0.0};
  LoopStats stats;
  for (int i = 0; i < steps && x.s < stop_at_s; ++i) {
    const MpcStepResult r = controller.step(x, last, road);
    check(x, r);
    stats.fallbacks += r.fallback != Fallback::none;
    stats.solved += r.solved;
    ++stats.steps;
    last = r.input;
    x = kinematic_plant(x, r.input, road, car.wheelbase, controller.config().ts);
    stats.v_max = std::max(stats.v_max, x.v);
    stats.d_abs_max = std::max(stats.d_abs_max, std::abs(x.d));
    stats.min_edge_margin = std::min(stats.min_edge_margin, edge_margin(x.d, x.mu, car, road.widths(x.s)));
  }
  stats.v_final = x.v;
  return stats;
}

void expect_admissible(const PathState<double>& x, const MpcStepResult& r) {
  const VehicleParams car;
  ASSERT_TRUE(std::isfinite(r.input.delta) && std::isfinite(r.input.a));
  EXPECT_TRUE(is_admissible(r.input, x.v, car, 1e-9))
      << "delta " << r.input.delta << " a " << r.input.a << " at v " << x.v;
}

TEST(MpcClosedLoop, StraightRoadReachesTheSpeedLimitOnTheCentreLine) {
  const SegmentRoad road({{2000.0, 0.0}}, 10.0, 10.0);
  MpcController controller(short_horizon(TerminalVariant::dd_adaptive), VehicleParams{});
  const LoopStats stats = run_loop(controller, road, {0, 0, 0, 0}, 240, expect_admissible);
  std::printf("straight: v_final %.4f m/s, max |d| %.2e m, fallbacks %d\n", stats.v_final, stats.d_abs_max,
              stats.fallbacks);
  EXPECT_NEAR(stats.v_final, 10.0, 0.05);
  EXPECT_LE(stats.v_max, 10.0 + 1e-6);
  EXPECT_LT(stats.d_abs_max, 0.01);
  EXPECT_EQ(stats.fallbacks, 0);
}

// Every solved step records its CPU time, which cannot exceed its wall-clock time on
// the one thread that solved it.
TEST(MpcClosedLoop, SolvedStepsRecordTheirCpuTimeWithinTheirWallTime) {
  const SegmentRoad road({{500.0, 0.0}}, 10.0, 10.0);
  MpcController controller(short_horizon(TerminalVariant::dd_adaptive), VehicleParams{});
  int solved = 0;
  run_loop(controller, road, {0, 0, 0, 0}, 20, [&](const PathState<double>&, const MpcStepResult& r) {
    if (!r.solved || r.iterations == 0) return;  // a hold at rest solves nothing
    ++solved;
    EXPECT_GT(r.solve_cpu_s, 0.0);
    EXPECT_LE(r.solve_cpu_s, r.solve_time_s + 1e-4);
  });
  EXPECT_GT(solved, 0);
}

TEST(MpcClosedLoop, CurvedRoadDdAdaptiveKeepsTerminalStatesInZdd) {
  const VehicleParams car;
  const SegmentRoad road = mpc_test::straight_then_bend(80.0, 30.0, M_PI / 2, 150.0, 10.0);
  for (TerminalVariant variant : {TerminalVariant::dd_adaptive, TerminalVariant::dd_fixed}) {
    MpcController controller(short_horizon(variant), car);
    int checked = 0;
    double worst_zdd = 0.0, worst_kmax_gap = 0.0;
    const LoopStats stats = run_loop(
        controller, road, {0, 0, 0, 0}, 700,
        [&](const PathState<double>& x, const MpcStepResult& r) {
          expect_admissible(x, r);
          ASSERT_EQ(static_cast<int>(r.plan_states.size()), controller.horizon_steps() + 2);
          ASSERT_EQ(static_cast<int>(r.plan_inputs.size()), controller.horizon_steps() + 1);
          if (!r.terminal_relaxed) {
            EXPECT_GE(r.kmax_used, r.kmax_ahead - 1e-12);  // one-sided smoothing
          }
          if (!r.solved) return;
          const PathState<double>& t = r.plan_states.back();
          const DiscriminatingDomain zdd{car, road.widths(t.s), r.kmax_used, r.v_bar};
          EXPECT_TRUE(zdd.contains({t.d, t.mu, t.v}, 1e-6))
              << "terminal d " << t.d << " mu " << t.mu << " v " << t.v << " bound " << zdd.speed_bound(t.d);
          worst_zdd = std::max(worst_zdd, t.v - zdd.speed_bound(t.d));
          worst_kmax_gap = std::max(worst_kmax_gap, r.kmax_ahead - r.kmax_used);
          ++checked;
        },
        260.0);
    std::printf("%s bend R=30: top speed %.2f m/s, max |d| %.3f m, min edge margin %.3f m, fallbacks %d/%d, "
                "worst terminal v - bound %.2e\n",
                terminal_name(variant).c_str(), stats.v_max, stats.d_abs_max, stats.min_edge_margin, stats.fallbacks,
                stats.steps, worst_zdd);
    EXPECT_GT(checked, 100);
    EXPECT_GT(stats.min_edge_margin, 0.0);
    EXPECT_EQ(stats.fallbacks, 0);
  }
}

TEST(MpcClosedLoop, ZeroVelocityShortHorizonTopsOutNearThreeMetresPerSecond) {
  const SegmentRoad road({{2000.0, 0.0}}, 10.0, 15.0);
  MpcController controller(short_horizon(TerminalVariant::zero_velocity), VehicleParams{});
  const LoopStats stats = run_loop(controller, road, {0, 0, 0, 0}, 200, expect_admissible);
  // v_{N+1} = 0 within 2 s allows at most a T = 3.2 m/s now with the car's a_max, 2.88
  // with the planning margin's 0.9 a_max.
  const double bound = controller.config().planning_accel_fraction * 1.6 * 2.0;
  std::printf("zero-velocity, 2 s horizon: top speed %.3f m/s (planning a_max * 2 s = %.2f)\n", stats.v_max, bound);
  EXPECT_GE(stats.v_max, 0.8 * bound);
  EXPECT_LE(stats.v_max, bound + 0.1);
}

TEST(MpcClosedLoop, FaultInjectionCountsPlanBackupThenFailsafeSteps) {
  const SegmentRoad road = mpc_test::straight_then_bend(300.0, 30.0, M_PI / 2, 150.0, 10.0);
  MpcController controller(short_horizon(TerminalVariant::dd_adaptive), VehicleParams{});
  const int N = controller.horizon_steps();
  controller.set_fault_injection({60, 60 + N + 10, 0});
  int backup = 0, failsafe = 0, solved_after = 0;
  int step = 0;
  run_loop(controller, road, {0, 0.1, 0, 0}, 200, [&](const PathState<double>& x, const MpcStepResult& r) {
    expect_admissible(x, r);
    ASSERT_EQ(static_cast<int>(r.plan_states.size()), N + 2);
    for (const auto& s : r.plan_states) ASSERT_TRUE(std::isfinite(s.s + s.d + s.mu + s.v));
    if (step >= 60 && step <= 60 + N + 10) {
      EXPECT_FALSE(r.solved);
      EXPECT_EQ(r.status, "fallback");
      EXPECT_EQ(r.fallback, step - 60 < N ? Fallback::plan_backup : Fallback::failsafe) << "step " << step;
    }
    backup += r.fallback == Fallback::plan_backup;
    failsafe += r.fallback == Fallback::failsafe;
    if (step > 60 + N + 10) solved_after += r.solved;
    ++step;
  });
  EXPECT_EQ(backup, N);
  EXPECT_EQ(failsafe, 11);
  EXPECT_EQ(controller.counters().plan_backup(), N);
  EXPECT_EQ(controller.counters().failsafe, 11);
  EXPECT_GT(solved_after, 50);
}

// A plant that drifts off the model (here a lateral push of 2.5 mm per step while it
// moves, as from a model mismatch) during a long failure: the backup's feedback holds
// d near its offset (the d measured at the first failed step; a constant lateral velocity c leaves
// the proportional-derivative law an offset of 2 zeta c / w = 0.067 m), where the
// previous plan's stored inputs, driven open loop, would have let it run off by the
// whole push.
TEST(MpcClosedLoop, TheBackupHoldsADriftingPlantNearItsOffset) {
  const SegmentRoad road = mpc_test::straight_then_bend(300.0, 30.0, M_PI / 2, 150.0, 10.0);
  const VehicleParams car;
  const MpcConfig config = short_horizon(TerminalVariant::dd_adaptive);
  MpcController controller(config, car);
  const int first = 100, last = first + 119;
  controller.set_fault_injection({first, last, 0});
  PathState<double> x{0, 0.0, 0, 0};
  Input<double> u{0.0, 0.0};
  double d_b = 0.0, worst = 0.0, v_at_first = 0.0, pushed = 0.0;
  for (int step = 0; step <= last; ++step) {
    const MpcStepResult r = controller.step(x, u, road);
    if (step == first) {
      d_b = x.d;
      v_at_first = x.v;
    }
    if (step >= first) {
      ASSERT_FALSE(r.solved);
      expect_admissible(x, r);
      worst = std::max(worst, std::abs(x.d - d_b));
    }
    u = r.input;
    x = kinematic_plant(x, u, road, car.wheelbase, config.ts);
    if (step >= first && x.v > 1.0) x.d += 0.0025, pushed += 0.0025;
  }
  std::printf("drifting plant: |d - d_b| at most %.3f m over 120 fallback steps (pushed %.3f m), v %.2f -> %.2f\n",
              worst, pushed, v_at_first, x.v);
  EXPECT_GT(pushed, 0.2);
  EXPECT_LT(worst, 0.1);
  EXPECT_LT(x.v, v_at_first - 3.0);
}

TEST(MpcController, NndkWithoutNetworkFileThrows) {
  try {
    MpcController controller(short_horizon(TerminalVariant::nndk_adaptive), VehicleParams{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no network file given"), std::string::npos) << e.what();
  }
}

// The backup tracker (the fallback and the fail-safe policy): admissible and finite
// for any state, braking with the profile's f sqrt(a_plan^2 - a_lat^2), no braking
// below a standstill.
TEST(MpcController, BackupTrackerBrakesWithinTheBudget) {
  const VehicleParams car;
  const MpcConfig config;
  const double a_plan = planning_car(car, config).a_comb_max;
  const mpc::BackupTracker tracker(car, config.backup, a_plan, config.feasibility_brake_fraction, config.ts);
  const SegmentRoad road({{500.0, 1.0 / 40.0}}, 10.0, 20.0);
  for (double v : {0.0, 0.01, 3.0, 8.0, 12.0, 30.0}) {
    for (double d : {-0.5, 0.0, 0.2, 3.0}) {
      for (double mu : {-0.2, 0.0, 0.1}) {
        const Input<double> u = tracker.input({10, d, mu, v}, 0.0, road);
        EXPECT_TRUE(is_admissible(u, v, car)) << v << " " << d << " " << mu;
        EXPECT_LE(u.a, 0.0);
        EXPECT_GE(u.a, -v / config.ts - 1e-12);
      }
    }
    if (v > 0.1 && v < 6.0) {
      // At mu = 0 on the offset the braking profile itself.
      const Input<double> u = tracker.input({10, 0.0, 0.0, v}, 0.0, road);
      const double a_lat = v * v / 40.0;
      EXPECT_NEAR(-u.a, config.feasibility_brake_fraction * std::sqrt(a_plan * a_plan - a_lat * a_lat), 1e-9) << v;
      EXPECT_NEAR(u.delta, std::atan(car.wheelbase / 40.0), 1e-12);  // the steady-state steering
    }
  }
  // Above the planning margin (a_lat 1.81 and 22.5 m/s^2): it still brakes.
  for (double v : {8.5, 30.0}) EXPECT_LT(tracker.input({10, 0.0, 0.0, v}, 0.0, road).a, -0.1) << v;
  for (double bad : {NAN, INFINITY})
    EXPECT_TRUE(is_admissible(tracker.input({10, bad, bad, 5.0}, bad, road), 5.0, car));
  EXPECT_TRUE(is_admissible(project_to_admissible({NAN, INFINITY}, 5.0, car), 5.0, car));
  EXPECT_TRUE(is_admissible(project_to_admissible({0.6, 1.6}, 20.0, car), 20.0, car));
}

// From the lane edge in a bend, heading out, the tracker brings the car back to its
// offset while it brakes (kinematic roll-out), without overshooting far.
TEST(MpcController, BackupTrackerReturnsToItsOffset) {
  const VehicleParams car;
  const MpcConfig config;
  const mpc::BackupTracker tracker(car, config.backup, planning_car(car, config).a_comb_max,
                                   config.feasibility_brake_fraction, config.ts);
  const SegmentRoad road({{500.0, -1.0 / 60.0}}, 10.0, 20.0);
  PathState<double> x{10, 0.35, 0.02, 9.0};
  double max_d = x.d, min_d = x.d;
  for (int k = 0; k < 100; ++k) {  // 5 s
    const Input<double> u = tracker.input(x, 0.1, road);
    ASSERT_TRUE(is_admissible(u, x.v, car)) << k;
    x = kinematic_plant(x, u, road, car.wheelbase, config.ts);
    max_d = std::max(max_d, x.d);
    min_d = std::min(min_d, x.d);
  }
  std::printf("backup from d = 0.35 m to d_b = 0.1 m: d %.3f m after 5 s, range [%.3f, %.3f], v %.2f m/s\n", x.d,
              min_d, max_d, x.v);
  EXPECT_NEAR(x.d, 0.1, 0.03);
  EXPECT_LT(max_d, 0.45);  // it starts heading outwards (mu = 0.02)
  EXPECT_GT(min_d, 0.05);  // damped: little overshoot
  EXPECT_LT(x.v, 9.0 - 2.0);  // a_lat 1.35 of 1.44 m/s^2 leaves little braking
}

// A limit of 14 m/s: the bend enters the look-ahead window when the Z_DD speed of the
// bend is no longer reachable within 2 s; the terminal bound is relaxed (braking at b)
// instead of leaving the NLP infeasible. No fallback, admissible inputs, on the road.
// A straight whose lane narrows on the left from 1.75 m to 1.2 m at s = 60 m.
class NarrowingRoad : public SegmentRoad {
 public:
  NarrowingRoad() : SegmentRoad({{500.0, 0.0}}, 10.0, 20.0) {}
  LaneWidths widths(double s) const override { return {s < 60.0 ? 1.75 : 1.2, 1.75}; }
};

// The backup's offset is clamped into the Z_DD band of the narrowest lane within its
// stopping window (the band the envelope's d_max comes from), not of the lane at the
// car: it stays in the narrow part it drives into before it stops.
TEST(MpcController, BackupOffsetIsInTheBandOfTheNarrowestLaneAhead) {
  const VehicleParams car;
  const MpcConfig config;
  const mpc::BackupTracker tracker(car, config.backup, planning_car(car, config).a_comb_max,
                                   config.feasibility_brake_fraction, config.ts);
  const NarrowingRoad road;
  const double factor = config.adaptive_kmax.stop_distance_factor;
  const double step = config.speed_limit_sample_step;
  const OffsetBand narrow = dd_offset_band(car, {1.2, 1.75});
  const OffsetBand wide = dd_offset_band(car, {1.75, 1.75});
  ASSERT_LT(narrow.upper, 0.6);
  // Fast, 40 m before the narrowing: it lies in the stopping window.
  const PathState<double> fast{20.0, 0.6, 0.0, 12.0};
  EXPECT_EQ(tracker.held_offset(fast.d, tracker.narrowest_ahead(fast, road, factor, step)), narrow.upper);
  // Slow there: the car stops before it, the lane at the car bounds d_b.
  const PathState<double> slow{20.0, 0.6, 0.0, 2.0};
  EXPECT_EQ(tracker.held_offset(slow.d, tracker.narrowest_ahead(slow, road, factor, step)), 0.6);
  EXPECT_EQ(tracker.held_offset(5.0, tracker.narrowest_ahead(slow, road, factor, step)), wide.upper);
  EXPECT_EQ(tracker.held_offset(std::nan(""), tracker.narrowest_ahead(slow, road, factor, step)), 0.0);
  // No window for a non-finite state: the lane at the car.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(tracker.narrowest_ahead({20.0, 0.0, 0.0, inf}, road, factor, step).left, 1.75);
  EXPECT_EQ(tracker.narrowest_ahead({70.0, 0.0, 0.0, 1e300}, road, factor, step).left, 1.2);
  // Through the fallback: the offset it holds and rolls out.
  mpc::OcpLayout layout;
  layout.N = 200;  // 10 s: the roll-out reaches the narrow part
  const mpc::FallbackPolicy fallback(layout, config, car);
  mpc::Plan plan;
  MpcStepResult r;
  fallback.apply(plan, fast, road, r);
  EXPECT_EQ(plan.backup_d, narrow.upper);
  ASSERT_GT(r.plan_states.back().s, 70.0);
  for (const PathState<double>& x : r.plan_states) {
    if (x.s >= 60.0) {
      EXPECT_LE(x.d, narrow.upper + 0.02) << "s " << x.s;
    }
  }
}

TEST(MpcClosedLoop, FastApproachRelaxesTheTerminalSetAndBrakes) {
  const VehicleParams car;
  const SegmentRoad road = mpc_test::straight_then_bend(150.0, 30.0, M_PI / 2, 150.0, 14.0);
  MpcController controller(short_horizon(TerminalVariant::dd_adaptive), car);
  int relaxed = 0;
  double v_in_bend = 0.0;
  const LoopStats stats = run_loop(
      controller, road, {0, 0, 0, 0}, 900,
      [&](const PathState<double>& x, const MpcStepResult& r) {
        expect_admissible(x, r);
        relaxed += r.terminal_relaxed;
        if (x.s > 160.0 && x.s < 190.0) v_in_bend = std::max(v_in_bend, x.v);
        if (!r.solved) return;
        const PathState<double>& t = r.plan_states.back();
        const DiscriminatingDomain zdd{car, road.widths(t.s), r.kmax_used, r.v_bar};
        EXPECT_TRUE(zdd.contains({t.d, t.mu, t.v}, 1e-6));
      },
      330.0);
  std::printf("fast approach (limit 14 m/s): top speed %.2f, in the bend %.2f m/s (Z_DD 6.93), relaxed steps %d, "
              "fallbacks %d, min edge margin %.3f m\n",
              stats.v_max, v_in_bend, relaxed, stats.fallbacks, stats.min_edge_margin);
  EXPECT_GT(relaxed, 0);
  EXPECT_EQ(stats.fallbacks, 0);
  EXPECT_GT(stats.min_edge_margin, 0.0);
  EXPECT_LT(v_in_bend, 7.2);
}

// nndk-adaptive with a stand-in network (h >= 0.25 is an ellipse in (d, mu) and
// v <= 1.24 / sqrt(kmax), inside the lateral-acceleration limit sqrt(1.6 / kmax), so a
// viable set): the network row holds at every solved terminal state while
// kmax <= 0.1; a tighter bend (kmax 0.125) switches to Z_DD, and back.
TEST(MpcClosedLoop, NndkUsesTheNetworkAndFallsBackToZddAboveItsRange) {
  const VehicleParams car;
  auto network = make_autodiff_terminal_function([](const auto& z, double kmax) {
    using T = std::decay_t<decltype(z[0])>;
    using std::tanh;
    const T margin = 1.0 - 4.0 * z[0] * z[0] - 25.0 * z[1] * z[1] - kmax * z[2] * z[2];
    return T(0.5 + 0.5 * tanh(margin));
  });
  const SegmentRoad road({{60.0, 0.0}, {40.0, 1.0 / 30.0}, {60.0, 0.0}, {15.0, 1.0 / 8.0}, {200.0, 0.0}}, 10.0, 10.0);
  MpcController controller(short_horizon(TerminalVariant::nndk_adaptive), car, network);
  int network_steps = 0, zdd_steps = 0, solved = 0;
  run_loop(controller, road, {0, 0, 0, 0}, 700, [&](const PathState<double>& x, const MpcStepResult& r) {
    expect_admissible(x, r);
    if (!r.solved) return;
    ++solved;
    const PathState<double>& t = r.plan_states.back();
    if (r.terminal_network) {
      EXPECT_LE(r.kmax_used, 0.1);
      EXPECT_FALSE(r.terminal_relaxed);
      EXPECT_EQ(r.terminal_fallback_reason, NetworkFallback::none);
      // The lane (1.75 m) is wider than the trained one: d_{N+1} stays inside the latter.
      EXPECT_LE(std::abs(t.d), network->d_max() + 1e-6);
      ++network_steps;
      // The network's speed axis is scaled to the planning margin's a_max (nlp.cpp).
      const double f = r.full_accel ? 1.0 : controller.config().planning_accel_fraction;
      EXPECT_GE(network->evaluate({t.d, t.mu, t.v / std::sqrt(f)}, std::max(r.kmax_used, 0.001), nullptr, nullptr),
                0.25 - 1e-6);
    } else {
      ++zdd_steps;
      EXPECT_NE(r.terminal_fallback_reason, NetworkFallback::none);
      const DiscriminatingDomain zdd{car, road.widths(t.s), r.kmax_used, r.v_bar};
      EXPECT_TRUE(zdd.contains({t.d, t.mu, t.v}, 1e-6));
    }
  }, 300.0);
  std::printf("Z_DD retries of network solves %d, full a_max retries %d\n", controller.counters().terminal_retries,
              controller.counters().full_accel_retries);
  std::printf("nndk-adaptive: %d solves, %d with the network, %d with Z_DD (kmax > 0.1), fallbacks %d\n", solved,
              network_steps, zdd_steps, controller.counters().plan_backup() + controller.counters().failsafe);
  EXPECT_GT(network_steps, 100);
  EXPECT_GT(zdd_steps, 10);
  EXPECT_EQ(controller.counters().failsafe, 0);
  EXPECT_EQ(controller.counters().plan_backup(), 0);
}

// Road-row screening is exact: on a narrow lane where the car cuts the bend up to the
// lane edge (road rows active), the screened controller applies the same inputs as one
// that keeps every road row.
TEST(MpcClosedLoop, RoadScreeningGivesTheSameInputsAsAllRows) {
  const VehicleParams car;
  // Half-width 1.35 m: on the centre line 0.44 m of margin (rows screened out), at the
  // apex none.
  const SegmentRoad road({{60.0, 0.0}, {47.0, 1.0 / 30.0}, {100.0, 0.0}}, 10.0, 10.0, LaneWidths{1.35, 1.35});
  MpcConfig screened = short_horizon(TerminalVariant::dd_adaptive);
  screened.weights.q_d = 0.2;  // let the progress reward push the car to the inner edge
  screened.weights.q_d_terminal = 2.0;
  MpcConfig all_rows = screened;
  all_rows.road_screening_margin = 0.0;
  MpcController a(screened, car), b(all_rows, car);
  PathState<double> x{0, 0, 0, 0};
  Input<double> last{0, 0};
  double worst_delta = 0, worst_a = 0, min_plan_margin = 1e9;
  for (int i = 0; i < 400 && x.s < 180.0; ++i) {
    const MpcStepResult ra = a.step(x, last, road), rb = b.step(x, last, road);
    ASSERT_TRUE(ra.solved && rb.solved) << "step " << i;
    worst_delta = std::max(worst_delta, std::abs(ra.input.delta - rb.input.delta));
    worst_a = std::max(worst_a, std::abs(ra.input.a - rb.input.a));
    for (const auto& p : rb.plan_states)
      min_plan_margin = std::min(min_plan_margin, edge_margin(p.d, p.mu, car, road.widths(p.s)));
    last = ra.input;
    x = kinematic_plant(x, ra.input, road, car.wheelbase, 0.05);
  }
  std::printf("road screening: max |ddelta| %.2e rad, max |da| %.2e m/s^2, min planned edge margin %.3f m, "
              "repeated solves %d\n",
              worst_delta, worst_a, min_plan_margin, a.counters().screening_repeats);
  EXPECT_LT(min_plan_margin, 0.01);  // the road rows were active
  EXPECT_LT(worst_delta, 1e-3);
  EXPECT_LT(worst_a, 1e-2);
}

// A broken measurement never produces a broken input.
TEST(MpcController, NonFiniteMeasurementStillGivesAnAdmissibleInput) {
  const VehicleParams car;
  const SegmentRoad road({{500.0, 0.02}}, 10.0, 10.0);
  MpcController controller(short_horizon(TerminalVariant::dd_adaptive), car);
  controller.step({0, 0, 0, 5}, {0, 0}, road);
  for (const PathState<double>& x : {PathState<double>{NAN, 0, 0, 5}, PathState<double>{1, 0, 0, INFINITY},
                                     PathState<double>{1, NAN, NAN, NAN}}) {
    const MpcStepResult r = controller.step(x, {0, 0}, road);
    EXPECT_FALSE(r.solved);
    EXPECT_TRUE(std::isfinite(r.input.delta) && std::isfinite(r.input.a));
    EXPECT_TRUE(is_admissible(r.input, std::isfinite(x.v) ? x.v : 0.0, car));
  }
  EXPECT_TRUE(controller.step({2, 0, 0, 5}, {0, 0}, road).solved);  // and it recovers
}

// The trained network of the learn step (models/, when it is there) loaded by file name.
TEST(MpcClosedLoop, NndkFromTheModelFile) {
  const std::string model =
      (std::filesystem::path(default_mpc_file()).parent_path().parent_path() / "models" / "nndk_elu_3x16.json").string();
  if (!std::ifstream(model)) GTEST_SKIP() << "no trained model at " << model;
  MpcConfig config = short_horizon(TerminalVariant::nndk_adaptive);
  config.nndk.network_file = model;
  const VehicleParams car;
  MpcController controller(config, car);
  const SegmentRoad road = mpc_test::straight_then_bend(60.0, 30.0, M_PI / 2, 100.0, 10.0);
  const LoopStats stats = run_loop(controller, road, {0, 0, 0, 0}, 300, expect_admissible, 150.0);
  std::printf("nndk-adaptive with %s: top speed %.2f m/s, %d solved of %d, Z_DD retries %d, fallbacks %d\n",
              model.c_str(), stats.v_max, stats.solved, stats.steps, controller.counters().terminal_retries,
              stats.fallbacks);
  EXPECT_GT(stats.solved, stats.steps * 9 / 10);
  EXPECT_GT(stats.min_edge_margin, 0.0);
}

TEST(MpcController, NndkWithAMissingNetworkFileNamesIt) {
  MpcConfig config = short_horizon(TerminalVariant::nndk_adaptive);
  config.nndk.network_file = "/nonexistent/net.json";
  try {
    MpcController controller(config, VehicleParams{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/net.json"), std::string::npos) << e.what();
  }
}

TEST(MpcController, ResetForgetsPlanAndCounters) {
  const SegmentRoad road({{500.0, 0.0}}, 10.0, 10.0);
  MpcController controller(short_horizon(TerminalVariant::dd_adaptive), VehicleParams{});
  PathState<double> x{0, 0, 0, 5};
  for (int i = 0; i < 5; ++i) controller.step(x, {0, 0}, road);
  EXPECT_EQ(controller.counters().steps, 5);
  controller.reset();
  EXPECT_EQ(controller.counters().steps, 0);
  const MpcStepResult r = controller.step({100, 0.1, 0.0, 3.0}, {0, 0}, road);  // far away: cold start
  EXPECT_TRUE(r.solved);
  EXPECT_NEAR(r.plan_states.front().s, 100.0, 1e-9);
}

}  // namespace
}  // namespace advroad
