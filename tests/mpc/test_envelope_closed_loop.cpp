// dd-envelope (SPEC section 8.1) in closed loop on the kinematic plant: the car stops
// behind a fixed obstacle (on a straight, in a bend, from speed, far along the road),
// holds at rest and drives on, brakes out of a bend into a tighter one, with every
// step's candidate feasible (recursive feasibility with the model as the plant).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "mpc/controller.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

using mpc_test::SegmentRoad;

// The planning a_max of the default car and configuration (0.9 * 1.6 m/s^2).
constexpr double kPlanningAccel = 1.44;

struct StopRun {
  double s_max = 0.0, v_final = 0.0, plan_s_max = 0.0;
  int steps = 0, solved = 0, fallbacks = 0;
  // Steps whose candidate (the previous plan shifted, plus one backup step) violates
  // this step's NLP: with the model as the plant, none (recursive feasibility).
  int candidate_infeasible = 0;
  int iterations = 0;
  double solve_time_s = 0.0;
};

// The kinematic plant from `x` with a fixed obstacle at s_obstacle.
// `horizon_s`: the MPC's; `observe`: called with every measured state and its step.
StopRun drive_to_obstacle(const RoadView& road, PathState<double> x, double s_obstacle, int steps,
                          double horizon_s = 2.0,
                          const std::function<void(const PathState<double>&, const MpcStepResult&)>& observe = {},
                          bool inner_stop_line = false, std::optional<double> inner_brake_from_s = {}) {
  MpcConfig config;
  config.terminal = parse_terminal("dd-envelope");
  config.horizon_s = horizon_s;
  config.envelope.inner_stop_line = inner_stop_line;
  if (inner_brake_from_s) config.envelope.inner_brake_from_s = *inner_brake_from_s;
  const VehicleParams car;
  MpcController controller(config, car);
  controller.set_obstacles({s_obstacle});
  Input<double> last{0.0, 0.0};
  StopRun run;
  for (int i = 0; i < steps; ++i) {
    const MpcStepResult r = controller.step(x, last, road);
    ++run.steps;
    run.solved += r.solved;
    run.fallbacks += r.fallback != Fallback::none;
    if (!r.candidate_violated.empty()) {
      ++run.candidate_infeasible;
      ADD_FAILURE() << "step " << i << " at s " << x.s << ", v " << x.v << ": candidate violates "
                    << r.candidate_violated << " by " << r.candidate_violation;
    }
    run.solve_time_s += r.solve_time_s;
    run.iterations += r.iterations;
    if (observe) observe(x, r);
    EXPECT_FALSE(r.terminal_relaxed);
    if (r.solved) {
      // mu_{N+1} = 0, except in the rest set (v_{N+1} = 0: the heading is frozen).
      if (r.plan_states.back().v > 0.0) {
        EXPECT_EQ(r.plan_states.back().mu, 0.0);
      }
      for (const PathState<double>& p : r.plan_states) run.plan_s_max = std::max(run.plan_s_max, p.s);
    }
    last = r.input;
    x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
    run.s_max = std::max(run.s_max, x.s);
  }
  run.v_final = x.v;
  return run;
}

TEST(EnvelopeTerminal, StopsBehindAFixedObstacleOnAStraight) {
  const SegmentRoad road({{600.0, 0.0}}, 10.0, 15.0);
  const StopRun run = drive_to_obstacle(road, {0.0, 0.2, 0.0, 10.0}, 150.0, 500);
  std::printf("straight: s_max %.2f m (obstacle 150), v_final %.4f m/s, solved %d/%d, mean solve %.2f ms\n",
              run.s_max, run.v_final, run.solved, run.steps, 1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_EQ(run.solved, run.steps);
  EXPECT_LE(run.s_max, 150.0 + 1e-4);
  EXPECT_LE(run.plan_s_max, 150.0 + 1e-4);  // Ipopt meets bounds within its tolerance
  EXPECT_GT(run.s_max, 140.0);  // it does drive up to it
  EXPECT_LT(run.v_final, 1e-3);
}

TEST(EnvelopeTerminal, StopsBehindAFixedObstacleInABend) {
  const auto road = mpc_test::straight_then_bend(60.0, 40.0, 1.2, 300.0, 15.0);
  const StopRun run = drive_to_obstacle(road, {0.0, -0.2, 0.0, 8.0}, 90.0, 400);
  std::printf("bend: s_max %.2f m (obstacle 90), v_final %.4f m/s, solved %d/%d, mean solve %.2f ms\n", run.s_max,
              run.v_final, run.solved, run.steps, 1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_EQ(run.solved, run.steps);
  EXPECT_LE(run.s_max, 90.0 + 1e-4);
  EXPECT_LE(run.plan_s_max, 90.0 + 1e-4);
  EXPECT_GT(run.s_max, 80.0);
  EXPECT_LT(run.v_final, 1e-3);
}

// A stop from speed at a fixed obstacle (a red light's stop line, 8.2): 50 and 80 km/h
// on a straight, every step solved down to the standstill, and then held there.
TEST(EnvelopeTerminal, StopsFromSpeedAtAFixedObstacleWithoutFallbacks) {
  for (double v0 : {13.89, 22.22}) {
    const SegmentRoad road({{800.0, 0.0}}, 10.0, v0);
    const double obstacle = 40.0 + v0 * 2.0 + v0 * v0 / (2.0 * kPlanningAccel);  // braking must begin after 2 s
    const StopRun run = drive_to_obstacle(road, {0.0, 0.1, 0.0, v0}, obstacle, 1000);
    std::printf("from %.2f m/s: s_max %.2f m (obstacle %.2f), v_final %.4f m/s, solved %d/%d, mean solve %.2f ms\n",
                v0, run.s_max, obstacle, run.v_final, run.solved, run.steps, 1e3 * run.solve_time_s / run.steps);
    EXPECT_EQ(run.fallbacks, 0) << "from " << v0;
    EXPECT_EQ(run.solved, run.steps) << "from " << v0;
    EXPECT_LE(run.s_max, obstacle + 1e-4);
    EXPECT_GT(run.s_max, obstacle - 5.0);
    EXPECT_LT(run.v_final, 1e-3);
  }
}

// The same stop more than a kilometre along the road (a red light on SUMO's Bologna
// network at s = 1179 m): the terminal bound s_{N+1} <= stop_by is active there, and
// Ipopt relaxes a bound by bound_relax_factor times its magnitude and at the end moves
// the point back inside it, off the dynamics by that much. At Ipopt's default 1e-8 that
// is 1.2e-5 m at 1200 m, above mpc.feasibility_tol: every converged solve of the
// approach refused, the car at rest short of the stop in the fail-safe policy.
TEST(EnvelopeTerminal, StopsAndHoldsAtAFixedObstacleFarAlongTheRoad) {
  const SegmentRoad road({{1500.0, 0.0}}, 10.0, 15.0);
  const double obstacle = 1200.0;
  int holds = 0;
  const StopRun run = drive_to_obstacle(road, {1150.0, 0.1, 0.0, 8.0}, obstacle, 400, 2.0,
                                        [&](const PathState<double>&, const MpcStepResult& r) {
                                          holds += r.status == "Hold_At_Rest";
                                        });
  std::printf("at 1.2 km: s_max %.4f m (obstacle %.0f), v_final %.4f m/s, solved %d/%d, %d holds, fallbacks %d\n",
              run.s_max, obstacle, run.v_final, run.solved, run.steps, holds, run.fallbacks);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_EQ(run.solved, run.steps);
  EXPECT_LE(run.s_max, obstacle + 1e-4);
  EXPECT_GT(run.s_max, obstacle - 0.06);  // at the stop, not short of it
  EXPECT_LT(run.v_final, 1e-3);
  EXPECT_GT(holds, 100);  // standing there without solves
}

// Standing at a stop (SPEC 8.2: "held behind an obstacle for 30 s, then released"):
// once at rest at the stop, every step's plan is to stay put, taken without a solve;
// when the obstacle moves on, the car drives up to the new one, every step solved.
TEST(EnvelopeTerminal, HoldsAtRestBehindAnObstacleWithoutSolvesThenDrivesOn) {
  const SegmentRoad road({{600.0, 0.0}}, 10.0, 15.0);
  MpcConfig config;
  config.terminal = parse_terminal("dd-envelope");
  const VehicleParams car;
  MpcController controller(config, car);
  PathState<double> x{0.0, 0.1, 0.0, 8.0};
  Input<double> last{0.0, 0.0};
  int fallbacks = 0, holds = 0, held_iterations = 0;
  auto drive = [&](double obstacle, int steps) {
    controller.set_obstacles({obstacle});
    for (int i = 0; i < steps; ++i) {
      const MpcStepResult r = controller.step(x, last, road);
      fallbacks += r.fallback != Fallback::none;
      if (r.status == "Hold_At_Rest") {
        ++holds;
        held_iterations += r.iterations;
        EXPECT_TRUE(r.solved);
        EXPECT_EQ(r.plan_states.back().v, 0.0);
        EXPECT_LE(r.plan_states.back().s, obstacle + 1e-9);
      }
      last = r.input;
      x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
      EXPECT_LE(x.s, obstacle + 1e-4);
    }
  };
  drive(80.0, 400 + 600);  // up to it and 30 s at rest there
  std::printf("held: %d steps, at s %.4f m (obstacle 80), v %.5f m/s, fallbacks %d\n", holds, x.s, x.v, fallbacks);
  EXPECT_GT(holds, 600);
  EXPECT_EQ(held_iterations, 0);
  EXPECT_GT(x.s, 80.0 - 0.06);
  const int held = holds;
  drive(160.0, 600);  // released
  std::printf("released: s %.2f m (obstacle 160), v %.5f m/s, fallbacks %d\n", x.s, x.v, fallbacks);
  EXPECT_EQ(fallbacks, 0);
  EXPECT_GT(x.s, 150.0);
  EXPECT_GT(holds, held);  // at rest at the new stop again
  EXPECT_EQ(controller.counters().holds, holds);
}

// Leaving a mild bend near its lateral limit while braking for a tight one, in closed
// loop with the model as the plant: every candidate feasible (drive_to_obstacle checks
// each step), no fallback.
TEST(EnvelopeTerminal, BrakesOutOfABendIntoATighterOneWithFeasibleCandidates) {
  const SegmentRoad road({{60.0, 0.0}, {150.0, -0.005}, {50.0, 0.0}, {60.0, 0.04}, {300.0, 0.0}}, 20.0, 20.0,
                         {1.5, 1.5});
  const StopRun run = drive_to_obstacle(road, {0.0, 0.0, 0.0, 16.0}, 1e9, 600);
  std::printf("bend exit: s %.1f m, solved %d/%d, mean solve %.2f ms\n", run.s_max, run.solved, run.steps,
              1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_GT(run.s_max, 320.0);
}

// Without obstacles, on a known road: the whole way, every step solved, never relaxed.
TEST(EnvelopeTerminal, DrivesABendWithoutFallbacks) {
  const auto road = mpc_test::straight_then_bend(80.0, 30.0, 1.2, 400.0, 15.0);
  const StopRun run = drive_to_obstacle(road, {0.0, 0.2, 0.0, 5.0}, 1e9, 500);
  std::printf("bend, no obstacle: s %.1f m, solved %d/%d, mean solve %.2f ms\n", run.s_max, run.solved, run.steps,
              1e3 * run.solve_time_s / run.steps);
  EXPECT_EQ(run.fallbacks, 0);
  EXPECT_GT(run.s_max, 200.0);
}

// A road's end (the route's end in SUMO) at a long horizon (here 6 s), the model as the
// plant. With only x_{N+1} bound by V (no braking cap, no stop line) the optimum
// cruises and then brakes for the stop at U(v)'s full planning a_max over the horizon,
// so the measured state runs above the envelope (which brakes at f a_plan), and a
// fallback's braking could not take over there (the country road's fallbacks before
// the route's end, docs/design/guarantee.md). With the braking cap
// (mpc.envelope.inner_brake_from_s) or the stop line (mpc.envelope.inner_stop_line)
// every node after the cap's start stays within braking at f a_plan of the end, and so
// does the car at every step whose plan is still moving (a plan that ends at rest, the
// rest set, is its own backup: the rows are off).
TEST(EnvelopeTerminal, BrakingCapOrStopLineKeepsTheCarInsideTheEnvelopeBeforeTheRoadsEnd) {
  const double end = 330.0;
  const SegmentRoad road({{end, 0.0}}, 10.0, 22.22);
  const double b = MpcConfig{}.feasibility_brake_fraction * kPlanningAccel;
  struct Case {
    const char* name;
    bool line;
    double cap_from_s;
    bool inside;
  };
  for (const Case& c : {Case{"neither", false, 0.0, false}, Case{"the braking cap", false, 0.5, true},
                        Case{"the stop line", true, 0.0, true}}) {
    double worst_excess = -1e9;  // max over the moving steps of v^2 - 2 b (end - s)
    const StopRun run = drive_to_obstacle(
        road, {0.0, 0.1, 0.0, 22.0}, 1e9, 700, 6.0,
        [&](const PathState<double>& x, const MpcStepResult& r) {
          if (r.plan_states.back().v > 0.0) worst_excess = std::max(worst_excess, x.v * x.v - 2.0 * b * (end - x.s));
        },
        c.line, c.cap_from_s);
    std::printf("road end at 6 s, %s: s_max %.2f m (end %.0f), v_final %.4f m/s, solved %d/%d, "
                "largest v^2 - 2 b (end - s) %.4f m^2/s^2, Ipopt iterations per step %.2f, mean solve %.2f ms\n",
                c.name, run.s_max, end, run.v_final, run.solved, run.steps, worst_excess,
                double(run.iterations) / run.steps, 1e3 * run.solve_time_s / run.steps);
    EXPECT_EQ(run.fallbacks, 0) << c.name;
    EXPECT_EQ(run.solved, run.steps) << c.name;
    EXPECT_LE(run.s_max, end + 1e-4) << c.name;
    EXPECT_GT(run.s_max, end - 1.0) << c.name;
    EXPECT_LT(run.v_final, 1e-3) << c.name;
    if (c.inside)
      EXPECT_LE(worst_excess, 1e-3) << c.name;
    else
      EXPECT_GT(worst_excess, 10.0) << c.name;  // braking at 1.44 instead of 1.152 m/s^2 for seconds
  }
}

}  // namespace
}  // namespace advroad
