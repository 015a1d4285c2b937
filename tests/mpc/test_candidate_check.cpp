// The recursive-feasibility check (mpc/candidate_check.hpp): the candidate is
// dynamically consistent with the NLP, feasible every step when the plant is the model
// and the terminal set is recursively feasible (dd-envelope), and flagged, with the
// violated group, when the measured state leaves what the plan can absorb.
#include <gtest/gtest.h>

#include <cstdio>

#include "model/curvilinear.hpp"
#include "mpc/candidate_check.hpp"
#include "mpc/controller.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

using mpc_test::SegmentRoad;

TEST(CandidateCheck, TrapezoidStepSolvesTheNlpsDynamicsRows) {
  const SegmentRoad road({{50.0, 0.0}, {60.0, 0.04}, {50.0, -0.02}}, 10.0, 15.0);
  const VehicleParams car;
  const double ts = 0.05;
  for (const PathState<double> x : {PathState<double>{45.0, 0.3, 0.05, 12.0}, PathState<double>{100.0, -0.4, -0.1, 3.0}}) {
    const Input<double> u{0.08, -0.7};
    const PathState<double> next = mpc::trapezoid_step(x, u, road, car.wheelbase, ts);
    const PathState<double> r =
        trapezoid_residual(x, next, u, road.curvature(x.s).kappa, road.curvature(next.s).kappa, car.wheelbase, ts);
    EXPECT_LT(std::abs(r.s) + std::abs(r.d) + std::abs(r.mu) + std::abs(r.v), 1e-12);
    EXPECT_GT(next.s, x.s);
  }
}

// In a curvature blend, where the continuous steady-state steering would leave mu off
// zero at the next node, the backup step lands on mu = 0 and brakes within U(v).
TEST(CandidateCheck, BackupStepHoldsTheHeadingOnTheNodes) {
  const SegmentRoad road({{50.0, 0.0}, {60.0, 0.04}, {50.0, -0.02}}, 10.0, 15.0);
  const VehicleParams car;
  for (const double s : {46.0, 50.0, 108.0, 112.0}) {
    const PathState<double> x{s, 0.2, 0.0, 5.0};  // a_lat <= 1.0 m/s^2 in the 0.04 bend
    const mpc::BackupStep step = mpc::backup_step(x, road, car, 0.05);
    EXPECT_LT(std::abs(step.next.mu), 1e-9) << "s = " << s;
    EXPECT_LT(step.input.a, -1.0);
    const double a_lat = lateral_accel(x.v, step.input.delta, car.wheelbase);
    EXPECT_LE(a_lat * a_lat + step.input.a * step.input.a, car.a_comb_max * car.a_comb_max * (1 + 1e-9));
  }
  const mpc::BackupStep standing = mpc::backup_step({20.0, 0.0, 0.0, 0.0}, road, car, 0.05);
  EXPECT_EQ(standing.next.v, 0.0);
}

struct CandidateStats {
  int steps = 0, checked = 0, infeasible = 0, fallbacks = 0, solver_failures = 0, relaxed = 0;
  double worst = 0.0;
};

// The kinematic plant (RK4, 10 sub-steps: the model up to the integration) from x.
CandidateStats drive(const std::string& terminal, const RoadView& road, PathState<double> x, int steps,
                     const FaultInjection& fault = {}) {
  MpcConfig config;
  config.terminal = parse_terminal(terminal);
  const VehicleParams car;
  MpcController controller(config, car);
  controller.set_fault_injection(fault);
  Input<double> last{0.0, 0.0};
  CandidateStats stats;
  for (int i = 0; i < steps && x.s < road.length() - 5.0; ++i) {
    const MpcStepResult r = controller.step(x, last, road);
    ++stats.steps;
    stats.checked += r.candidate_checked;
    stats.infeasible += !r.candidate_violated.empty();
    stats.fallbacks += r.fallback != Fallback::none;
    stats.solver_failures += r.fallback != Fallback::none && r.candidate_violated.empty();
    stats.relaxed += r.terminal_relaxed;
    stats.worst = std::max(stats.worst, r.candidate_violation);
    if (!r.candidate_violated.empty())
      std::printf("  step %d: candidate violates %s by %.3g\n", i, r.candidate_violated.c_str(), r.candidate_violation);
    last = r.input;
    x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
  }
  std::printf("%s: %d steps, %d checked, %d candidate-infeasible (largest violation %.3g), %d fallbacks, %d relaxed\n",
              terminal.c_str(), stats.steps, stats.checked, stats.infeasible, stats.worst, stats.fallbacks, stats.relaxed);
  return stats;
}

// Two bends and a lower limit: the envelope brakes for each within the horizon.
SegmentRoad bends_road() {
  SegmentRoad road({{80.0, 0.0}, {40.0, 0.05}, {60.0, 0.0}, {50.0, -0.03}, {150.0, 0.0}}, 10.0, 15.0);
  road.add_speed_zone(300.0, 8.0);
  return road;
}

TEST(CandidateCheck, TheModelAsPlantKeepsEveryEnvelopeCandidateFeasible) {
  const CandidateStats stats = drive("dd-envelope", bends_road(), {0.0, 0.0, 0.0, 5.0}, 700);
  EXPECT_GT(stats.steps, 300);
  EXPECT_EQ(stats.checked, stats.steps - 1);  // every step but the first has a plan
  EXPECT_EQ(stats.infeasible, 0);
  EXPECT_LE(stats.worst, mpc::kCandidateTolerance);
  EXPECT_EQ(stats.relaxed, 0);
  EXPECT_EQ(stats.fallbacks, 0);
}

// Failed solves (injected) with a feasible candidate are the solver's failures, not
// candidate-infeasible steps, and the candidates of the shifted plan that follows
// stay feasible.
TEST(CandidateCheck, InjectedSolveFailuresAreSolverFailuresWithFeasibleCandidates) {
  const CandidateStats stats = drive("dd-envelope", bends_road(), {0.0, 0.0, 0.0, 5.0}, 200, {100, 104, 0});
  EXPECT_EQ(stats.fallbacks, 5);
  EXPECT_EQ(stats.solver_failures, 5);
  EXPECT_EQ(stats.infeasible, 0);
}

// A measured state pushed towards the lane's edge (as a plant's slip would, in the
// extreme): the old plan's inputs from there leave the road, and the step says so.
TEST(CandidateCheck, AMeasuredStateDisplacedLaterallyIsFlagged) {
  MpcConfig config;
  config.terminal = parse_terminal("none");
  const VehicleParams car;
  const SegmentRoad road({{400.0, 0.0}}, 10.0, 10.0);
  MpcController controller(config, car);
  PathState<double> x{0.0, 0.0, 0.0, 8.0};
  Input<double> last{0.0, 0.0};
  for (int i = 0; i < 20; ++i) {
    const MpcStepResult r = controller.step(x, last, road);
    EXPECT_TRUE(r.candidate_violated.empty()) << "step " << i << ": " << r.candidate_violated;
    last = r.input;
    x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
  }
  // Lane half-width 1.75 m, car half-width 0.9085 m: at d = 0.9 m a corner is 5.85 cm
  // outside.
  PathState<double> displaced = x;
  displaced.d = 0.9;
  const MpcStepResult r = controller.step(displaced, last, road);
  EXPECT_TRUE(r.candidate_checked);
  EXPECT_EQ(r.candidate_violated, "road");
  EXPECT_NEAR(r.candidate_violation, 0.9 + car.half_width() - 1.75, 2e-3);
}

}  // namespace
}  // namespace advroad
