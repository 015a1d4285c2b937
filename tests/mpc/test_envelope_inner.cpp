// dd-envelope's bound on the inner nodes after mpc.envelope.inner_from_s
// (terminal_envelope.cpp), the cold start that brakes under it (warm_start.cpp), and a
// long-horizon solve whose plan keeps it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "mpc/controller.hpp"
#include "mpc/nlp.hpp"
#include "mpc/terminal_set.hpp"
#include "mpc/warm_start.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

MpcConfig envelope_config(double horizon_s) {
  MpcConfig config;
  config.terminal = parse_terminal("dd-envelope");
  config.horizon_s = horizon_s;
  return config;
}

// A fast car 40 m before an R = 30 m bend: V in the bend is below sqrt(a_plan / kappa)
// = 6.6 m/s, far below the car's 10 m/s, and braking at b reaches it before the bend.
const mpc_test::SegmentRoad& bend_road() {
  static const auto road = mpc_test::straight_then_bend(70.0, 30.0, 1.0, 100.0, 22.0);
  return road;
}
const PathState<double> kFast{30.0, 0.1, 0.0, 10.0};

TEST(EnvelopeInnerNodes, BoundFromTheFirstNodeAfterInnerFromS) {
  const MpcConfig config = envelope_config(9.0);
  const VehicleParams car;
  const auto set = mpc::make_terminal_set("dd-envelope", {&config, car, planning_car(car, config), nullptr});
  const mpc::TerminalChoice choice = set->choose({kFast, &bend_road()});
  ASSERT_EQ(choice.form, "envelope");
  const int first = static_cast<int>(std::round(config.envelope.inner_from_s / config.ts)) + 1;  // 41
  for (double s : {35.0, 60.0, 75.0, 100.0, 190.0}) {
    EXPECT_EQ(set->inner_speed_bound(choice, first - 1, s), kInf) << s;
    const double bound = set->inner_speed_bound(choice, first, s);
    // V of the bends alone: at least V of x_{N+1}, which also stops at the road's end.
    EXPECT_GE(bound, set->speed_bound_at(choice, s, 0.0, {1.5, 1.5}) - 1e-9) << s;
    EXPECT_EQ(set->inner_speed_bound(choice, config.horizon_steps(), s), bound) << s;
  }
  EXPECT_LT(set->inner_speed_bound(choice, first, 80.0), 6.6);  // in the bend
  EXPECT_NEAR(set->inner_speed_bound(choice, first, 80.0), set->speed_bound_at(choice, 80.0, 0.0, {1.5, 1.5}), 1e-9);
  // 10 m before the road's end, where x_{N+1} must be nearly at rest, the bound is the
  // speed limit.
  const double end = bend_road().length();
  EXPECT_LT(set->speed_bound_at(choice, end - 10.0, 0.0, {1.5, 1.5}), 5.0);
  EXPECT_NEAR(set->inner_speed_bound(choice, first, end - 10.0), 22.0, 1e-6);
  mpc::TerminalChoice rest = choice;
  rest.form = "envelope-rest";  // a plan ending at rest is its own backup: no inner bound
  EXPECT_EQ(set->inner_speed_bound(rest, first, 70.0), kInf);

  MpcConfig off = config;
  off.envelope.inner_from_s = 0.0;
  const auto unbound = mpc::make_terminal_set("dd-envelope", {&off, car, planning_car(car, off), nullptr});
  const mpc::TerminalChoice c = unbound->choose({kFast, &bend_road()});
  for (int k = 1; k <= off.horizon_steps(); ++k) EXPECT_EQ(unbound->inner_speed_bound(c, k, 70.0), kInf) << k;
}

// The moving set caps the braking of the inputs from the first node after
// inner_brake_from_s on at V's braking f a_plan, and says so to the controller (the
// candidate's and the fallback's braking follow it); the rest set, a horizon shorter
// than that time and the other terminal sets cap nothing.
TEST(EnvelopeInnerNodes, BrakeCapFromTheFirstNodeAfterInnerBrakeFromS) {
  const MpcConfig config = envelope_config(9.0);
  const VehicleParams car;
  const VehicleParams plan_car = planning_car(car, config);
  const auto set = mpc::make_terminal_set("dd-envelope", {&config, car, plan_car, nullptr});
  const mpc::TerminalChoice choice = set->choose({kFast, &bend_road()});
  ASSERT_EQ(choice.form, "envelope");
  const mpc::BrakeCap cap = set->brake_cap(choice);
  EXPECT_EQ(cap.from_node, static_cast<int>(std::round(config.envelope.inner_brake_from_s / config.ts)) + 1);
  EXPECT_NEAR(cap.cap, config.feasibility_brake_fraction * plan_car.a_comb_max, 1e-12);
  EXPECT_TRUE(cap.active(config.horizon_steps()));
  EXPECT_EQ(cap.max_brake(cap.from_node - 1), kInf);
  EXPECT_EQ(cap.max_brake(cap.from_node), cap.cap);
  mpc::SolveData data;
  set->apply(choice, data);
  EXPECT_EQ(data.brake_cap.from_node, cap.from_node);
  EXPECT_EQ(data.brake_cap.cap, cap.cap);

  mpc::TerminalChoice rest = choice;
  rest.form = "envelope-rest";
  EXPECT_FALSE(set->brake_cap(rest).active(config.horizon_steps()));
  MpcConfig short_horizon = envelope_config(0.5);
  const auto short_set = mpc::make_terminal_set("dd-envelope", {&short_horizon, car, plan_car, nullptr});
  EXPECT_FALSE(short_set->brake_cap(short_set->choose({kFast, &bend_road()})).active(short_horizon.horizon_steps()));
  MpcConfig adaptive = config;
  adaptive.terminal = parse_terminal("dd-adaptive");
  const auto zdd = mpc::make_terminal_set("dd-adaptive", {&adaptive, car, plan_car, nullptr});
  EXPECT_FALSE(zdd->brake_cap(zdd->choose({kFast, &bend_road()})).active(adaptive.horizon_steps()));
}

// The rollout brakes at feasibility_brake_fraction * a_plan ahead of the nodes V bounds,
// and steers back towards the measured offset from a heading pointing out of the lane.
TEST(EnvelopeInnerNodes, ColdStartBrakesUnderTheBoundAndHoldsTheLane) {
  const MpcConfig config = envelope_config(9.0);
  const VehicleParams car;
  const auto set = mpc::make_terminal_set("dd-envelope", {&config, car, planning_car(car, config), nullptr});
  const PathState<double> heading_out{kFast.s, kFast.d, 0.05, kFast.v};
  const mpc::TerminalChoice choice = set->choose({heading_out, &bend_road()});
  Ipopt::SmartPtr<mpc::PathFollowingNlp> nlp = new mpc::PathFollowingNlp(
      config.horizon_steps(), config.ts, car, config.weights, set->constraint_pieces(), nullptr);
  const mpc::OcpLayout layout = nlp->layout();
  mpc::PrimalDual start = nlp->start();
  const mpc::WarmStart warm(layout, config, car);
  EXPECT_TRUE(warm.build(start, mpc::Plan{}, heading_out, bend_road(), *set, choice));  // the rollout
  const double brake = config.feasibility_brake_fraction * planning_car(car, config).a_comb_max;
  double worst_excess = -kInf, max_abs_d = 0.0;
  for (int k = 0; k <= layout.N; ++k) {
    const int b = layout.var(k, 0);
    const PathState<double> x{start.x[b + mpc::kS], start.x[b + mpc::kD], start.x[b + mpc::kMu], start.x[b + mpc::kV]};
    const Input<double> u{start.x[b + mpc::kDelta], start.x[b + mpc::kA]};
    EXPECT_GE(u.a, -brake - 1e-12) << k;
    EXPECT_LE(u.a, 0.0) << k;
    const PathState<double> next = mpc::rk4_path_step(x, u, bend_road(), car.wheelbase, config.ts);
    EXPECT_NEAR(start.x[layout.var(k + 1, mpc::kS)], next.s, 1e-12) << k;
    EXPECT_NEAR(start.x[layout.var(k + 1, mpc::kV)], next.v, 1e-12) << k;
    max_abs_d = std::max(max_abs_d, std::abs(x.d));
    if (k >= 1) worst_excess = std::max(worst_excess, x.v - set->inner_speed_bound(choice, k, x.s));
  }
  std::printf("cold start: max |d| %.3f m, largest v - V over the bound nodes %+.3f m/s\n", max_abs_d, worst_excess);
  EXPECT_LT(max_abs_d, 0.6);       // holding the heading alone drifts metres off over 9 s
  EXPECT_LT(worst_excess, 0.05);   // the caps were set on the constant-speed pass's s
}

// The largest v_k - V(s_k) over the plan's nodes from `first` to N, V of the set chosen
// at the plan's first state.
double largest_excess(const MpcConfig& config, const MpcStepResult& r, int first) {
  const VehicleParams car;
  const auto set = mpc::make_terminal_set("dd-envelope", {&config, car, planning_car(car, config), nullptr});
  MpcConfig bound = config;
  bound.envelope.inner_from_s = 2.0;
  const auto with_bound = mpc::make_terminal_set("dd-envelope", {&bound, car, planning_car(car, bound), nullptr});
  const mpc::TerminalChoice choice = with_bound->choose({r.plan_states[0], &bend_road()});
  double worst = -kInf;
  for (int k = first; k <= config.horizon_steps(); ++k)
    worst = std::max(worst, r.plan_states[k].v - with_bound->inner_speed_bound(choice, k, r.plan_states[k].s));
  return worst;
}

// 9 s plans from the fast state, the model driving (the next measurement is the plan's
// x_1): from the fourth step on (the first plans' bounds were set near the rollout's
// s_k) every node after inner_from_s is within V at the plan's own s_k up to the step's
// change of s_k (the bound is set at the warm start's), not only x_{N+1}; without the
// bound the plans run far above V there (they cut the bend).
TEST(EnvelopeInnerNodes, LongHorizonPlansStayWithinTheEnvelopeAfterInnerFromS) {
  const int first = 41;
  for (const double inner_from_s : {2.0, 0.0}) {
    MpcConfig config = envelope_config(9.0);
    config.envelope.inner_from_s = inner_from_s;
    MpcController mpc(config, VehicleParams{});
    PathState<double> x = kFast;
    Input<double> u{0.0, 0.0};
    double worst = -kInf;
    int solved = 0;
    for (int step = 0; step < 15; ++step) {
      const MpcStepResult r = mpc.step(x, u, bend_road());
      if (r.solved && step >= 3) {
        worst = std::max(worst, largest_excess(config, r, first));
        ++solved;
      }
      x = r.plan_states[1];
      u = r.input;
    }
    std::printf("inner_from_s %.0f s: %d plans, largest v - V after node %d %+.4f m/s\n", inner_from_s, solved,
                first - 1, worst);
    EXPECT_GE(solved, 10) << inner_from_s;
    if (inner_from_s > 0)
      EXPECT_LT(worst, 0.01);
    else
      EXPECT_GT(worst, 0.5);
  }
}

// mpc.envelope.inner_brake_from_s: 9 s plans towards a road's end (a stop the inner
// nodes' speed bound leaves to x_{N+1}) brake from the first input after it on at most
// at f a_plan, and so lie within V of the stop there, not only at x_{N+1};
// without the cap they cruise longer and brake harder, above V.
TEST(EnvelopeInnerNodes, BrakeCapKeepsTheInnerNodesWithinTheStopsEnvelope) {
  static const mpc_test::SegmentRoad to_the_end({{260.0, 0.0}}, 10.0, 20.0);
  for (const bool cap : {true, false}) {
    MpcConfig config = envelope_config(9.0);
    config.envelope.inner_brake_from_s = cap ? 0.5 : 0.0;
    // The first node within V of the bends (2 s) and after the cap's start (0.5 s).
    const int first = static_cast<int>(std::round(config.envelope.inner_from_s / config.ts)) + 1;
    const VehicleParams car;
    const double brake = config.feasibility_brake_fraction * planning_car(car, config).a_comb_max;
    MpcController mpc(config, car);
    PathState<double> x{0.0, 0.0, 0.0, 18.0};
    Input<double> u{0.0, 0.0};
    double worst_excess = -kInf, hardest = 0.0;
    int solved = 0;
    for (int step = 0; step < 60; ++step) {
      const MpcStepResult r = mpc.step(x, u, to_the_end);
      if (r.solved && step >= 3) {
        const auto set = mpc::make_terminal_set("dd-envelope", {&config, car, planning_car(car, config), nullptr});
        const mpc::TerminalChoice choice = set->choose({r.plan_states[0], &to_the_end});
        for (int k = first; k <= config.horizon_steps(); ++k) {
          const PathState<double>& node = r.plan_states[k];
          worst_excess = std::max(worst_excess, node.v - set->speed_bound_at(choice, node.s, node.d, {1.75, 1.75}));
          hardest = std::max(hardest, -r.plan_inputs[k].a);
        }
        ++solved;
      }
      x = r.plan_states[1];
      u = r.input;
    }
    std::printf("brake cap %d: %d plans, hardest braking after node %d %.3f m/s^2 (cap %.3f), largest v - V %+.4f m/s\n",
                cap, solved, first - 1, hardest, brake, worst_excess);
    EXPECT_GE(solved, 50) << cap;
    if (cap) {
      EXPECT_LE(hardest, brake + 1e-6);
      EXPECT_LT(worst_excess, 0.05);
    } else {
      EXPECT_GT(hardest, brake + 0.1);
      EXPECT_GT(worst_excess, 0.5);
    }
  }
}

// The cap's comparison argument is exact only where V brakes at f a_plan, on straights.
// A bend right before the road's end, where V brakes with what the steering leaves,
// puts the plan's capped nodes above V of the stop (docs/design/guarantee.md, the
// braking cap, gives the figures this prints). What holds: x_{N+1} within V, no
// fail-safe step, and the car stops before the end.
TEST(EnvelopeInnerNodes, BendBeforeTheRoadsEndStopsWithTheTerminalStateWithinV) {
  static const mpc_test::SegmentRoad bend_then_end({{120.0, 0.0}, {45.0, 1.0 / 50.0}, {6.0, 0.0}}, 10.0, 20.0);
  const MpcConfig config = envelope_config(9.0);
  const VehicleParams car;
  const int N = config.horizon_steps();
  const int cap_from = static_cast<int>(std::round(config.envelope.inner_brake_from_s / config.ts)) + 1;
  const auto set = mpc::make_terminal_set("dd-envelope", {&config, car, planning_car(car, config), nullptr});
  MpcController mpc(config, car);
  PathState<double> x{0.0, 0.0, 0.0, 14.0};
  Input<double> u{0.0, 0.0};
  double worst_inner = -kInf, worst_terminal = -kInf, worst_s = 0.0;
  int moving_plans = 0, fallbacks = 0, failsafe = 0, candidates_infeasible = 0;
  for (int step = 0; step < 800 && !(step > 10 && x.v < 1e-3); ++step) {
    const MpcStepResult r = mpc.step(x, u, bend_then_end);
    fallbacks += r.fallback != Fallback::none;
    failsafe += r.fallback == Fallback::failsafe;
    candidates_infeasible += !r.candidate_violated.empty();
    // Plans of the moving set (a plan ending at rest is its own backup).
    if (r.solved && step >= 3 && r.plan_states.back().v > 1e-3) {
      const mpc::TerminalChoice choice = set->choose({r.plan_states[0], &bend_then_end});
      for (int k = cap_from; k <= N + 1; ++k) {
        const PathState<double>& node = r.plan_states[k];
        const double excess = node.v - set->speed_bound_at(choice, node.s, node.d, {1.75, 1.75});
        if (k > N) worst_terminal = std::max(worst_terminal, excess);
        else if (excess > worst_inner) worst_inner = excess, worst_s = node.s;
      }
      ++moving_plans;
    }
    x = r.plan_states[1];
    u = r.input;
  }
  std::printf("bend before the end: %d moving plans, %d fallback steps, %d candidate-infeasible steps; largest v - V "
              "at the inner nodes from %d %+.3f m/s (s = %.1f m), at x_N+1 %+.4f m/s; at rest at s = %.2f of %.2f m\n",
              moving_plans, fallbacks, candidates_infeasible, cap_from, worst_inner, worst_s, worst_terminal, x.s,
              bend_then_end.length());
  EXPECT_GE(moving_plans, 100);
  EXPECT_EQ(failsafe, 0);
  EXPECT_LT(worst_terminal, 0.01);
  EXPECT_LT(x.v, 1e-3);
  EXPECT_LE(x.s, bend_then_end.length() + 1e-6);
}

}  // namespace
}  // namespace advroad
