// The controller's parts on their own: solve attempts, Ipopt session, warm start,
// fallback policy and the terminal sets' policies.
#include <gtest/gtest.h>

#include <cmath>

#include "model/error.hpp"
#include "mpc/admissible.hpp"
#include "mpc/fallback_policy.hpp"
#include "mpc/ipopt_session.hpp"
#include "mpc/solve_attempts.hpp"
#include "mpc/terminal_set.hpp"
#include "mpc/warm_start.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

using mpc::SolveAttempt;

mpc::TerminalChoice choice(std::string_view form, bool network = false) {
  mpc::TerminalChoice c;
  c.form = form;
  c.network = network;
  c.kmax = c.kmax_used = 0.02;
  return c;
}

// --- solve attempts ------------------------------------------------------------------

TEST(SolveAttempts, MarginSolveThenFullAccelRetry) {
  mpc::AttemptInputs in;
  in.terminal = choice("zdd");
  in.plan_duals = true;
  const auto attempts = mpc::solve_attempts(in);
  ASSERT_EQ(attempts.size(), 2u);
  EXPECT_EQ(attempts[0].kind, SolveAttempt::Kind::first);
  EXPECT_FALSE(attempts[0].full_accel);
  EXPECT_TRUE(attempts[0].warm_duals);
  EXPECT_TRUE(attempts[0].may_reuse_structure);
  EXPECT_LT(attempts[0].max_iter, 0);  // the configured one
  EXPECT_EQ(attempts[1].kind, SolveAttempt::Kind::full_accel_retry);
  EXPECT_TRUE(attempts[1].full_accel && attempts[1].reported_full_accel && attempts[1].primal_only);
  EXPECT_FALSE(attempts[1].warm_duals || attempts[1].may_reuse_structure);
}

// From a rollout the first solve is repeated with the cold barrier before the
// full-a_max retry; warm starts never use it.
TEST(SolveAttempts, AColdStartIsRetriedWithTheColdBarrier) {
  mpc::AttemptInputs in;
  in.terminal = choice("envelope");
  in.cold_start = true;
  const auto attempts = mpc::solve_attempts(in);
  ASSERT_EQ(attempts.size(), 3u);
  EXPECT_EQ(attempts[0].kind, SolveAttempt::Kind::first);
  EXPECT_FALSE(attempts[0].cold_barrier);
  EXPECT_EQ(attempts[1].kind, SolveAttempt::Kind::cold_barrier_retry);
  EXPECT_TRUE(attempts[1].cold_barrier);
  EXPECT_FALSE(attempts[1].full_accel);
  EXPECT_EQ(attempts[2].kind, SolveAttempt::Kind::full_accel_retry);
  EXPECT_FALSE(attempts[2].cold_barrier);
  in.cold_start = false;
  for (const SolveAttempt& a : mpc::solve_attempts(in)) EXPECT_FALSE(a.cold_barrier);
}

TEST(SolveAttempts, TerminalRetryComesFirstAndTheFullRetryUsesItsSet) {
  mpc::AttemptInputs in;
  in.terminal = choice("network", true);
  in.terminal_retry = choice("zdd");
  const auto attempts = mpc::solve_attempts(in);
  ASSERT_EQ(attempts.size(), 3u);
  EXPECT_EQ(attempts[1].kind, SolveAttempt::Kind::terminal_retry);
  EXPECT_EQ(attempts[1].terminal.form, "zdd");
  EXPECT_FALSE(attempts[1].full_accel);
  EXPECT_EQ(attempts[2].terminal.form, "zdd");
  EXPECT_TRUE(attempts[2].full_accel);
}

TEST(SolveAttempts, AfterAFullAccelStepTheMarginIsTriedWithACapAndNoDuals) {
  mpc::AttemptInputs in;
  in.terminal = choice("zdd");
  in.after_full = true;
  in.plan_duals = true;
  in.configured_max_iter = 100;
  const auto attempts = mpc::solve_attempts(in);
  EXPECT_EQ(attempts[0].max_iter, mpc::kMarginTryIterations);
  EXPECT_FALSE(attempts[0].warm_duals);
  in.try_margin = false;  // too fast for the margin: straight to the full a_max
  const auto full = mpc::solve_attempts(in);
  ASSERT_EQ(full.size(), 1u);
  EXPECT_TRUE(full[0].full_accel && full[0].reported_full_accel);
  EXPECT_LT(full[0].max_iter, 0);
}

TEST(SolveAttempts, AnInjectedFailureHasOneAttemptWithTheInjectedLimit) {
  mpc::AttemptInputs in;
  in.terminal = choice("network", true);
  in.terminal_retry = choice("zdd");
  in.injected = true;
  in.injected_max_iter = 0;
  const auto attempts = mpc::solve_attempts(in);
  ASSERT_EQ(attempts.size(), 1u);
  EXPECT_EQ(attempts[0].max_iter, 0);
}

// --- Ipopt session -------------------------------------------------------------------

// min (x - 1)^2 + (y + 2)^2 s.t. x + y >= 0.
class SmallQp final : public Ipopt::TNLP {
 public:
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nj, Ipopt::Index& nh,
                    IndexStyleEnum& style) override {
    n = 2, m = 1, nj = 2, nh = 2, style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    xl[0] = xl[1] = -10, xu[0] = xu[1] = 10, gl[0] = 0, gu[0] = 1e20;
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool init_z, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    x[0] = x[1] = 3.0;
    return !init_z && !init_lambda;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = (x[0] - 1) * (x[0] - 1) + (x[1] + 2) * (x[1] + 2);
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    g[0] = 2 * (x[0] - 1), g[1] = 2 * (x[1] + 2);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    g[0] = x[0] + x[1];
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* r,
                  Ipopt::Index* c, Ipopt::Number* v) override {
    if (!v) r[0] = r[1] = 0, c[0] = 0, c[1] = 1;
    else v[0] = v[1] = 1.0;
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number sigma, Ipopt::Index, const Ipopt::Number*,
              bool, Ipopt::Index, Ipopt::Index* r, Ipopt::Index* c, Ipopt::Number* v) override {
    if (!v) r[0] = c[0] = 0, r[1] = c[1] = 1;
    else v[0] = v[1] = 2 * sigma;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution[0] = x[0], solution[1] = x[1];
  }
  double solution[2] = {0, 0};
};

TEST(IpoptSession, SolvesAgainAndHonoursTheIterationLimit) {
  mpc::IpoptSession session({{"print_level", "0"}, {"sb", "yes"}, {"max_iter", "50"}}, LinearSolver::ldlt);
  EXPECT_EQ(session.configured_max_iter(), 50);
  Ipopt::SmartPtr<SmallQp> qp = new SmallQp;
  const Ipopt::SmartPtr<Ipopt::TNLP> tnlp(GetRawPtr(qp));
  EXPECT_TRUE(mpc::converged(session.solve(tnlp, -1, false, false)));
  EXPECT_GT(session.iteration_count(), 0);
  EXPECT_NEAR(qp->solution[0], 1.5, 1e-6);  // the constraint is active: x + y = 0
  EXPECT_NEAR(qp->solution[1], -1.5, 1e-6);
  const Ipopt::ApplicationReturnStatus capped = session.solve(tnlp, 0, false, true);  // ReOptimizeTNLP
  EXPECT_EQ(mpc::status_name(capped), "Maximum_Iterations_Exceeded");
  EXPECT_FALSE(mpc::converged(capped));
}

TEST(IpoptSession, ARejectedOptionIsAnInputError) {
  const std::vector<std::pair<std::string, std::string>> bad = {{"no_such_option", "1"}};
  EXPECT_THROW((mpc::IpoptSession{bad, LinearSolver::ldlt}), InputError);
  EXPECT_EQ(mpc::status_name(Ipopt::Solved_To_Acceptable_Level), "Solved_To_Acceptable_Level");
}

// --- warm start and fallback -----------------------------------------------------------

class PlanParts : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.horizon_s = 0.5;  // N = 10
    terminal_ = mpc::make_terminal_set("dd-adaptive", {&config_, car_, car_, nullptr});
    nlp_ = new mpc::PathFollowingNlp(config_.horizon_steps(), config_.ts, car_, config_.weights,
                                     terminal_->constraint_pieces(), nullptr);
    layout_ = nlp_->layout();
    start_ = nlp_->start();
  }
  int N() const { return layout_.N; }
  PathState<double> state(const mpc::PrimalDual& p, int k) const {
    const int b = layout_.var(k, 0);
    return {p.x[b + mpc::kS], p.x[b + mpc::kD], p.x[b + mpc::kMu], p.x[b + mpc::kV]};
  }

  MpcConfig config_;
  VehicleParams car_;
  std::unique_ptr<mpc::TerminalSet> terminal_;
  Ipopt::SmartPtr<mpc::PathFollowingNlp> nlp_;
  mpc::OcpLayout layout_;
  mpc::PrimalDual start_;
  const mpc_test::SegmentRoad road_ = mpc_test::straight_then_bend(20.0, 40.0, 1.0, 100.0, 12.0);
};

TEST_F(PlanParts, ColdStartIsTheModelRolledOutFromTheMeasurement) {
  const mpc::WarmStart warm(layout_, config_, car_);
  mpc::Plan none;
  const PathState<double> x0{5.0, 0.2, 0.01, 8.0};
  warm.build(start_, none, x0, road_, *terminal_, terminal_->choose({x0, &road_}));
  EXPECT_FALSE(start_.has_duals);
  EXPECT_EQ(state(start_, 0).d, x0.d);
  for (int k = 0; k <= N(); ++k) {
    const int b = layout_.var(k, 0);
    const PathState<double> next =
        mpc::rk4_path_step(state(start_, k), {start_.x[b + mpc::kDelta], 0.0}, road_, car_.wheelbase, config_.ts);
    EXPECT_NEAR(state(start_, k + 1).s, next.s, 1e-12) << k;
    EXPECT_NEAR(state(start_, k + 1).d, next.d, 1e-12) << k;
  }
}

TEST_F(PlanParts, AnOlderPlanIsShiftedByItsAgePlusOne) {
  const mpc::WarmStart warm(layout_, config_, car_);
  mpc::Plan plan;
  plan.valid = true;
  plan.age = 2;
  plan.point = start_;
  for (int k = 0; k <= N() + 1; ++k) plan.point.x[layout_.var(k, mpc::kS)] = 10.0 * k;
  const PathState<double> x0{25.0, 0.0, 0.0, 8.0};
  warm.build(start_, plan, x0, road_, *terminal_, terminal_->choose({x0, &road_}));
  EXPECT_EQ(state(start_, 0).s, 25.0);  // the measurement
  for (int k = 1; k + 3 <= N() + 1; ++k) EXPECT_EQ(state(start_, k).s, 10.0 * (k + 3)) << k;
}

// After a fallback step the next solve starts from the backup it rolled out, shifted by
// one step, at short horizons; beyond 4 s from the older plan shifted by its age + 1
// (warm_start.cpp: the backup is far from a long horizon's optimum).
TEST_F(PlanParts, AfterAFallbackTheStartIsTheBackupOnlyAtShortHorizons) {
  mpc::Plan plan;
  plan.valid = true;
  plan.age = 1;
  plan.point = start_;
  plan.backup_x.assign(layout_.num_vars(), 0.0);
  for (int k = 0; k <= N() + 1; ++k) {
    plan.point.x[layout_.var(k, mpc::kS)] = 10.0 * k;
    plan.backup_x[layout_.var(k, mpc::kS)] = 1.0 * k;
  }
  const PathState<double> x0{0.5, 0.0, 0.0, 8.0};
  const mpc::WarmStart warm(layout_, config_, car_);
  warm.build(start_, plan, x0, road_, *terminal_, terminal_->choose({x0, &road_}));
  EXPECT_FALSE(start_.has_duals);
  for (int k = 1; k + 1 <= N() + 1; ++k) EXPECT_EQ(state(start_, k).s, 1.0 * (k + 1)) << k;
  MpcConfig long_horizon = config_;
  long_horizon.horizon_s = 5.0;  // the layout's N stays: only the horizon decides
  const mpc::WarmStart warm_long(layout_, long_horizon, car_);
  warm_long.build(start_, plan, x0, road_, *terminal_, terminal_->choose({x0, &road_}));
  for (int k = 1; k + 2 <= N() + 1; ++k) EXPECT_EQ(state(start_, k).s, 10.0 * (k + 2)) << k;
}

// Every fallback step applies the backup manoeuvre from the measured state, holding
// the d measured at the episode's first step, and predicts it rolled out; it counts
// as plan-backup for N steps after the last plan, then as fail-safe (and the plan
// stops being a warm start; the rolled-out backup is one instead).
TEST_F(PlanParts, FallbackFollowsTheBackupManoeuvreFromTheMeasuredState) {
  const mpc::FallbackPolicy fallback(layout_, config_, car_);
  mpc::Plan plan;
  plan.valid = true;
  plan.point = start_;
  for (int k = 0; k <= N() + 1; ++k) {
    plan.point.x[layout_.var(k, mpc::kS)] = 5.0 + 0.4 * k;
    plan.point.x[layout_.var(k, mpc::kD)] = 0.1;
    plan.point.x[layout_.var(k, mpc::kV)] = 8.0;
    if (k <= N()) plan.point.x[layout_.var(k, mpc::kA)] = 0.0;  // cruising: the profile's braking decides
  }
  for (int step = 1; step <= N() + 2; ++step) {
    // From the second step on the car is 0.1 m further left: the backup steers back.
    const PathState<double> measured{5.4, step == 1 ? 0.05 : 0.15, 0.0, 8.0};
    MpcStepResult r;
    fallback.apply(plan, measured, road_, r);
    EXPECT_EQ(r.fallback, step <= N() ? Fallback::plan_backup : Fallback::failsafe) << step;
    EXPECT_EQ(plan.valid, step <= N()) << step;
    EXPECT_EQ(r.status, "fallback");
    ASSERT_EQ(r.plan_states.size(), static_cast<std::size_t>(N() + 2));
    ASSERT_EQ(r.plan_inputs.size(), static_cast<std::size_t>(N() + 1));
    EXPECT_EQ(r.plan_states.front().s, measured.s);
    EXPECT_EQ(plan.backup_d, 0.05);
    const Input<double> expected = fallback.tracker().input(measured, 0.05, road_);
    EXPECT_EQ(r.input.delta, expected.delta);
    EXPECT_EQ(r.input.a, expected.a);
    EXPECT_LT(r.input.a, 0.0);  // it brakes
    if (step == 1) {
      EXPECT_EQ(r.input.delta, 0.0);  // holding d on the straight at mu = 0
    } else {
      EXPECT_LT(r.input.delta, 0.0);  // back to d_b = 0.05
    }
    ASSERT_EQ(plan.backup_x.size(), static_cast<std::size_t>(layout_.num_vars()));
    EXPECT_EQ(plan.backup_x[layout_.var(N() + 1, mpc::kS)], r.plan_states.back().s);
    for (int k = 0; k <= N(); ++k) {
      EXPECT_TRUE(is_admissible(r.plan_inputs[k], r.plan_states[k].v, car_, 1e-12)) << k;
      const PathState<double> next = mpc::rk4_path_step(r.plan_states[k], r.plan_inputs[k], road_, car_.wheelbase, config_.ts);
      EXPECT_EQ(r.plan_states[k + 1].d, next.d) << k;
    }
    EXPECT_LT(r.plan_states.back().v, measured.v);
  }
  // Without any plan: the fail-safe policy, the same manoeuvre; heading left, it
  // steers right to hold its d.
  mpc::Plan none;
  MpcStepResult r;
  fallback.apply(none, {5.4, 0.05, 0.05, 8.0}, road_, r);
  EXPECT_EQ(r.fallback, Fallback::failsafe);
  EXPECT_LT(r.input.delta, 0.0);
  ASSERT_EQ(r.plan_states.size(), static_cast<std::size_t>(N() + 2));
}

// Where the plan braked harder than the backup's profile (its first nodes may brake
// with all of a_plan), the fallback brakes as the plan did at the same node, and
// beyond the plan's horizon at the profile's rate.
TEST_F(PlanParts, FallbackBrakesAtLeastAsThePlanDid) {
  const mpc::FallbackPolicy fallback(layout_, config_, car_);
  const double a_plan = planning_car(car_, config_).a_comb_max;
  mpc::Plan plan;
  plan.valid = true;
  plan.form = "envelope";  // dd-envelope's moving set, whose later nodes the cap bounds
  plan.brake_cap = {N(), config_.feasibility_brake_fraction * a_plan};  // solved within a cap
  plan.point = start_;
  for (int k = 0; k <= N() + 1; ++k) {
    plan.point.x[layout_.var(k, mpc::kS)] = 5.0 + 0.4 * k;
    plan.point.x[layout_.var(k, mpc::kV)] = 8.0;
    if (k <= N()) plan.point.x[layout_.var(k, mpc::kA)] = k < 10 ? -a_plan : 0.0;
  }
  const PathState<double> measured{5.4, 0.0, 0.0, 8.0};
  const double profile = fallback.tracker().braking(measured, 0.0);
  ASSERT_LT(profile, a_plan - 0.1);
  MpcStepResult r;
  fallback.apply(plan, measured, road_, r);  // age 1: node 1 of the plan
  EXPECT_NEAR(r.input.a, -a_plan, 1e-9);
  for (int i = 0; i + 1 < 9; ++i) EXPECT_NEAR(r.plan_inputs[i].a, -a_plan, 1e-9) << i;  // the plan's nodes 1..8
  EXPECT_NEAR(r.plan_inputs[9].a, -fallback.tracker().braking(r.plan_states[9], 0.0), 1e-9);  // node 10: the profile
  mpc::Plan none;
  fallback.apply(none, measured, road_, r);  // no plan: the profile
  EXPECT_NEAR(r.input.a, -profile, 1e-9);
  plan.form = "zdd";  // another set's plan, without a cap: the profile
  plan.brake_cap = {};
  plan.age = 0;
  fallback.apply(plan, measured, road_, r);
  EXPECT_NEAR(r.input.a, -profile, 1e-9);
}

// extend_with_backup keeps the given part and fills in the backup holding d_b: from
// d = d_b and mu = 0 on the lane's straight, d stays where it is.
TEST_F(PlanParts, ExtendingAPlanHoldsItsLastOffset) {
  const mpc::FallbackPolicy fallback(layout_, config_, car_);
  MpcStepResult r;
  r.plan_states = {{2.0, 0.2, 0.0, 6.0}, {2.3, 0.2, 0.0, 6.0}};
  r.plan_inputs = {{0.0, 0.0}};
  fallback.extend_with_backup(r, 0.2, road_);
  ASSERT_EQ(r.plan_states.size(), static_cast<std::size_t>(N() + 2));
  ASSERT_EQ(r.plan_inputs.size(), static_cast<std::size_t>(N() + 1));
  EXPECT_EQ(r.plan_states[1].s, 2.3);
  for (int k = 1; k <= N() + 1; ++k) {
    EXPECT_NEAR(r.plan_states[k].d, 0.2, 1e-9) << k;
    EXPECT_LE(r.plan_states[k].v, r.plan_states[k - 1].v) << k;
  }
}

// --- terminal sets' policies ----------------------------------------------------------

TEST_F(PlanParts, TerminalSetPolicies) {
  const PathState<double> x0{5.0, 0.0, 0.0, 8.0};
  const mpc::TerminalContext ctx{x0, &road_};
  const double kappa = 1.0 / 40.0;
  // dd-fixed: the whole road's kmax; dd-adaptive: the look-ahead window's (the bend
  // starts at 20 m, within reach of 8 m/s).
  auto fixed = mpc::make_terminal_set("dd-fixed", {&config_, car_, car_, nullptr});
  EXPECT_NEAR(fixed->choose(ctx).kmax_used, kappa, 1e-9);
  EXPECT_FALSE(fixed->retry(fixed->choose(ctx)).has_value());
  // nndk-adaptive: the network's set below its kmax_max, Z_DD above; the retry is Z_DD.
  auto network = make_autodiff_terminal_function([](const auto& z, double) {
    using T = std::decay_t<decltype(z[0])>;
    return T(z[0] * 0.0 + 1.0);
  });
  auto nndk = mpc::make_terminal_set("nndk-adaptive", {&config_, car_, car_, network});
  const mpc::TerminalChoice c = nndk->choose(ctx);
  ASSERT_TRUE(c.network);
  const auto retry = nndk->retry(c);
  ASSERT_TRUE(retry.has_value());
  EXPECT_FALSE(retry->network);
  EXPECT_EQ(retry->kmax, c.kmax_used);
  const mpc_test::SegmentRoad tight = mpc_test::straight_then_bend(5.0, 5.0, 1.0, 50.0, 12.0);  // kappa 0.2
  EXPECT_FALSE(nndk->choose({x0, &tight}).network);
  // zero-velocity: v_{N+1} = 0.
  auto zero = mpc::make_terminal_set("zero-velocity", {&config_, car_, car_, nullptr});
  mpc::SolveData data;
  data.lanes.assign(3, LaneWidths{});
  zero->apply(zero->choose(ctx), data);
  EXPECT_EQ(data.terminal_upper[mpc::kV], 0.0);
  EXPECT_THROW(mpc::make_terminal_set("dd", {&config_, car_, car_, nullptr}), InputError);
}

}  // namespace
}  // namespace advroad
