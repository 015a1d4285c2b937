// dd-envelope (SPEC section 8.1) in the NLP: its terminal row and the stop-line rows
// through the generic assembler against central differences, Ipopt's derivative
// checker, the rest set's progress penalty, and the configuration it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string_view>

#include "model/error.hpp"
#include "mpc/controller.hpp"
#include "mpc/nlp.hpp"
#include "mpc/terminal_set.hpp"
#include "ipopt_derivative_report.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

using mpc_test::SegmentRoad;

// The row v_{N+1}^2 - V_s^2(s_{N+1}) <= 0 through the assembler, on a stretch where V varies
// with s (braking for a bend), against central differences.
// dd-envelope's NLP of N stages through the generic assembler on `road`, lanes of 1.6 m
// left and 1.7 m right at every node, no terminal choice applied yet; `config` must
// outlive it.
struct EnvelopeNlp {
  std::unique_ptr<mpc::TerminalSet> set;
  Ipopt::SmartPtr<mpc::PathFollowingNlp> nlp;

  // The set's choice for a car measured at `measured` on `road`, applied to the NLP's
  // data (its x0 left as it is).
  mpc::TerminalChoice apply_choice(const PathState<double>& measured, const RoadView& road) const {
    mpc::TerminalContext ctx;
    ctx.measured = measured;
    ctx.road = &road;
    mpc::TerminalChoice choice = set->choose(ctx);
    set->apply(choice, nlp->data());
    return choice;
  }
};

EnvelopeNlp envelope_nlp(int N, const MpcConfig& config, const RoadView& road) {
  const VehicleParams car;
  EnvelopeNlp e;
  e.set = mpc::make_terminal_set("dd-envelope", {&config, car, planning_car(car, config), nullptr});
  e.nlp = new mpc::PathFollowingNlp(N, 0.05, car, config.weights, e.set->constraint_pieces(), nullptr);
  auto& data = e.nlp->data();
  data.road = &road;
  for (auto& lane : data.lanes) lane = {1.6, 1.7};
  return e;
}

TEST(EnvelopeTerminal, RowDerivativesMatchCentralDifferencesThroughTheAssembler) {
  constexpr int N = 3;
  MpcConfig config;
  const auto road = mpc_test::straight_then_bend(14.0, 10.0, 1.0, 100.0, 12.0);
  const EnvelopeNlp envelope = envelope_nlp(N, config, road);
  const auto& nlp = envelope.nlp;
  envelope.apply_choice({5.0, 0.0, 0.0, 6.0}, road);
  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nj, nh, style);
  const auto owner = nlp->row_owner(nlp->layout().num_rows() - 1);  // the full layout's last row (m: the rows Ipopt sees)
  ASSERT_GE(owner.piece, 0);
  EXPECT_STREQ(nlp->piece(owner.piece).name(), "envelope-row");

  std::vector<Ipopt::Index> jr(nj), jc(nj), hr(nh), hc(nh);
  nlp->eval_jac_g(n, nullptr, false, m, nj, jr.data(), jc.data(), nullptr);
  nlp->eval_h(n, nullptr, false, 1.0, m, nullptr, false, nh, hr.data(), hc.data(), nullptr);
  const auto& L = nlp->layout();
  const int s_col = L.var(N + 1, mpc::kS), v_col = L.var(N + 1, mpc::kV);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double s_end : {7.3, 8.9, 10.2, 11.55}) {
    std::vector<double> x(n);
    for (int k = 0; k <= N + 1; ++k) {
      x[L.var(k, mpc::kS)] = 5.0 + (s_end - 5.0) * k / (N + 1);
      x[L.var(k, mpc::kD)] = 0.3 * u(rng);
      x[L.var(k, mpc::kMu)] = 0.1 * u(rng);
      x[L.var(k, mpc::kV)] = 6.0 + u(rng);
      if (k <= N) x[L.var(k, mpc::kDelta)] = 0.1 * u(rng), x[L.var(k, mpc::kA)] = u(rng);
    }
    std::vector<double> lambda(m, 0.0);
    lambda[m - 1] = 0.7;
    auto row_value = [&](const std::vector<double>& at) {
      std::vector<double> g(m);
      nlp->eval_g(n, at.data(), true, m, g.data());
      return g[m - 1];
    };
    auto jacobian_row = [&](const std::vector<double>& at) {
      std::vector<double> values(nj), row(n, 0.0);
      nlp->eval_jac_g(n, at.data(), true, m, nj, nullptr, nullptr, values.data());
      for (int e = 0; e < nj; ++e)
        if (jr[e] == m - 1) row[jc[e]] += values[e];
      return row;
    };
    std::vector<double> hv(nh);
    nlp->eval_h(n, x.data(), true, 0.0, m, lambda.data(), true, nh, nullptr, nullptr, hv.data());
    double h_ss = 0.0;
    for (int e = 0; e < nh; ++e)
      if (hr[e] == s_col && hc[e] == s_col) h_ss += hv[e];
    const std::vector<double> row = jacobian_row(x);
    const double h = 1e-6;
    std::vector<double> xp = x, xm = x;
    xp[s_col] += h;
    xm[s_col] -= h;
    EXPECT_NEAR(row[s_col], (row_value(xp) - row_value(xm)) / (2 * h), 1e-6) << "s " << s_end;
    EXPECT_NEAR(row[v_col], 2.0 * x[v_col], 1e-12);
    EXPECT_NEAR(h_ss, lambda[m - 1] * (jacobian_row(xp)[s_col] - jacobian_row(xm)[s_col]) / (2 * h), 1e-4)
        << "s " << s_end;
    EXPECT_GT(row[s_col], 0.0) << "s " << s_end;  // V falls towards the bend: the row grows with s
  }
}

// The stop line of the inner nodes, v_{k+1}^2 - 2 b (stop_by - s_{k+1}) <= e_0
// (envelope_stop_piece.hpp), through the assembler near a road's end, where the
// screening keeps its rows: its Jacobian and Hessian against central differences, its
// bound e_0 for a measured state above the line, and its rows left out far from a stop.
TEST(EnvelopeTerminal, StopLineRowsMatchCentralDifferencesThroughTheAssembler) {
  constexpr int N = 10;
  MpcConfig config;
  config.envelope.inner_stop_line = true;
  const SegmentRoad road({{60.0, 0.0}}, 10.0, 12.0);
  const EnvelopeNlp envelope = envelope_nlp(N, config, road);
  const auto& nlp = envelope.nlp;
  auto& data = nlp->data();
  data.x0 = {30.0, 0.0, 0.0, 8.0};
  envelope.apply_choice(data.x0, road);
  const double b = config.feasibility_brake_fraction * planning_car(VehicleParams{}, config).a_comb_max;
  EXPECT_DOUBLE_EQ(data.stop_line_s, 60.0);
  EXPECT_DOUBLE_EQ(data.stop_line_brake, b);
  nlp->screen_envelope_stop_rows();
  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nj, nh, style);
  // The stop rows Ipopt sees, by their index among the active rows, and their nodes.
  const auto& L = nlp->layout();
  std::vector<std::pair<int, int>> rows;  // (active row, node)
  for (int full = 0, active = 0; full < L.num_rows(); ++full) {
    if (!nlp->row_active(full)) continue;
    const auto owner = nlp->row_owner(full);
    if (std::string_view(nlp->piece(owner.piece).name()) == "envelope-stop") rows.push_back({active, owner.instance + 1});
    ++active;
  }
  ASSERT_EQ(static_cast<int>(rows.size()), N);  // nodes 1..N, not N+1

  std::vector<Ipopt::Index> jr(nj), jc(nj), hr(nh), hc(nh);
  nlp->eval_jac_g(n, nullptr, false, m, nj, jr.data(), jc.data(), nullptr);
  nlp->eval_h(n, nullptr, false, 1.0, m, nullptr, false, nh, hr.data(), hc.data(), nullptr);
  std::vector<double> g_lower(m), g_upper(m), x_lower(n), x_upper(n);
  nlp->get_bounds_info(n, x_lower.data(), x_upper.data(), m, g_lower.data(), g_upper.data());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(n);
  for (int k = 0; k <= N + 1; ++k) {
    x[L.var(k, mpc::kS)] = 30.0 + 0.45 * k + 0.1 * u(rng);
    x[L.var(k, mpc::kD)] = 0.3 * u(rng);
    x[L.var(k, mpc::kMu)] = 0.1 * u(rng);
    x[L.var(k, mpc::kV)] = 9.0 + u(rng);
    if (k <= N) x[L.var(k, mpc::kDelta)] = 0.1 * u(rng), x[L.var(k, mpc::kA)] = u(rng);
  }
  auto g_of = [&](const std::vector<double>& at) {
    std::vector<double> g(m);
    nlp->eval_g(n, at.data(), true, m, g.data());
    return g;
  };
  auto jacobian_of = [&](const std::vector<double>& at, int row) {
    std::vector<double> values(nj), out(n, 0.0);
    nlp->eval_jac_g(n, at.data(), true, m, nj, nullptr, nullptr, values.data());
    for (int e = 0; e < nj; ++e)
      if (jr[e] == row) out[jc[e]] += values[e];
    return out;
  };
  const std::vector<double> g = g_of(x);
  for (const auto& [row, node] : rows) {
    const int s_col = L.var(node, mpc::kS), v_col = L.var(node, mpc::kV);
    EXPECT_NEAR(g[row], x[v_col] * x[v_col] - 2.0 * b * (60.0 - x[s_col]), 1e-9) << "node " << node;
    EXPECT_EQ(g_upper[row], 0.0) << "node " << node;  // v_0^2 = 64 < 2 b 30: below the line
    const std::vector<double> jac = jacobian_of(x, row);
    for (int col : {s_col, v_col}) {
      std::vector<double> xp = x, xm = x;
      xp[col] += 1e-6;
      xm[col] -= 1e-6;
      EXPECT_NEAR(jac[col], (g_of(xp)[row] - g_of(xm)[row]) / 2e-6, 1e-6) << "node " << node << " col " << col;
      // The Hessian of lambda * row against differences of its Jacobian.
      std::vector<double> lambda(m, 0.0), hv(nh);
      lambda[row] = 0.6;
      nlp->eval_h(n, x.data(), true, 0.0, m, lambda.data(), true, nh, nullptr, nullptr, hv.data());
      for (int other : {s_col, v_col}) {
        double h = 0.0;
        for (int e = 0; e < nh; ++e)
          if ((hr[e] == std::max(col, other) && hc[e] == std::min(col, other))) h += hv[e];
        const double diff = 0.6 * (jacobian_of(xp, row)[other] - jacobian_of(xm, row)[other]) / 2e-6;
        EXPECT_NEAR(h, diff, 1e-5) << "node " << node << " (" << col << ", " << other << ")";
      }
    }
    EXPECT_NEAR(jac[s_col], 2.0 * b, 1e-12);
    EXPECT_NEAR(jac[v_col], 2.0 * x[v_col], 1e-12);
  }

  // Above the line (the plant's mismatch): the bound is the measured excess.
  data.x0 = {40.0, 0.0, 0.0, 9.0};
  nlp->get_bounds_info(n, x_lower.data(), x_upper.data(), m, g_lower.data(), g_upper.data());
  EXPECT_NEAR(g_upper[rows.front().first], 81.0 - 2.0 * b * 20.0, 1e-9);
  // Far from the stop every row is implied by the speed bound: none left in the NLP.
  data.x0 = {-2000.0, 0.0, 0.0, 9.0};
  nlp->screen_envelope_stop_rows();
  for (int full = 0; full < L.num_rows(); ++full) {
    if (std::string_view(nlp->piece(nlp->row_owner(full).piece).name()) == "envelope-stop") {
      EXPECT_FALSE(nlp->row_active(full));
    }
  }
}

TEST(EnvelopeTerminal, IpoptDerivativeCheckerReportsNoErrors) {
  const std::string report = mpc_test::ipopt_derivative_report(
      parse_terminal("dd-envelope"), mpc_test::straight_then_bend(10.0, 10.0, 1.2, 100.0, 12.0));
  EXPECT_NE(report.find("Starting derivative checker for second derivatives"), std::string::npos);
  EXPECT_NE(report.find("No errors detected by derivative checker"), std::string::npos) << report.substr(0, 4000);
}

TEST(EnvelopeTerminal, RefusesAKmaxUnknownAboveTheCarsSteeringBound) {
  MpcConfig config;
  config.terminal = parse_terminal("dd-envelope");
  config.envelope.beyond_known = BeyondKnown::adversarial_road;
  config.envelope.kmax_unknown = 0.2;
  VehicleParams car;
  car.delta_max = 0.4;  // tan(0.4) / (2.68 + 0.34 tan(0.4)) ~ 0.16
  try {
    MpcController controller(config, car);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.envelope.kmax_unknown"), std::string::npos) << e.what();
  }
}

// The rest set's progress penalty w sum_{k=1..N+1} s_k (rest_progress_piece.hpp),
// through the assembler: on only in the rest set, the objective and its gradient
// against the same problem without it and against central differences, the Hessian
// unchanged (the term is linear), and the rows and their bounds unchanged (a cost term
// only).
TEST(EnvelopeTerminal, RestProgressPenaltyIsOnlyACostOfTheRestSet) {
  constexpr int N = 8;
  constexpr double w = 0.7;
  MpcConfig config;
  config.envelope.rest_progress_penalty = w;
  const SegmentRoad road({{60.0, 0.0}}, 10.0, 12.0);
  const EnvelopeNlp envelope = envelope_nlp(N, config, road);
  const auto& set = envelope.set;
  const auto& nlp = envelope.nlp;
  auto& data = nlp->data();
  data.x0 = {55.0, 0.0, 0.0, 0.6};
  mpc::TerminalChoice choice = envelope.apply_choice(data.x0, road);
  EXPECT_EQ(data.rest_progress_penalty, 0.0) << choice.form;  // the moving set: off
  choice.form = "envelope-rest";
  data.clear_terminal();
  set->apply(choice, data);
  EXPECT_EQ(data.rest_progress_penalty, w);
  EXPECT_EQ(data.terminal_upper[mpc::kV], 0.0);

  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nj, nh, style);
  const auto& L = nlp->layout();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(n);
  for (int k = 0; k <= N + 1; ++k) {
    x[L.var(k, mpc::kS)] = 55.0 + 0.02 * k + 0.01 * u(rng);
    x[L.var(k, mpc::kD)] = 0.3 * u(rng);
    x[L.var(k, mpc::kMu)] = 0.1 * u(rng);
    x[L.var(k, mpc::kV)] = 0.3 + 0.2 * u(rng);
    if (k <= N) x[L.var(k, mpc::kDelta)] = 0.1 * u(rng), x[L.var(k, mpc::kA)] = u(rng);
  }
  struct Eval {
    double f = 0.0;
    std::vector<double> grad, g, g_lower, g_upper, hessian;
  };
  auto evaluate = [&](const std::vector<double>& at) {
    Eval e;
    e.grad.resize(n), e.g.resize(m), e.g_lower.resize(m), e.g_upper.resize(m), e.hessian.resize(nh);
    std::vector<double> x_lower(n), x_upper(n), lambda(m, 0.3);
    nlp->eval_f(n, at.data(), true, e.f);
    nlp->eval_grad_f(n, at.data(), true, e.grad.data());
    nlp->eval_g(n, at.data(), true, m, e.g.data());
    nlp->get_bounds_info(n, x_lower.data(), x_upper.data(), m, e.g_lower.data(), e.g_upper.data());
    nlp->eval_h(n, at.data(), true, 1.0, m, lambda.data(), true, nh, nullptr, nullptr, e.hessian.data());
    return e;
  };
  const Eval on = evaluate(x);
  double sum_s = 0.0;
  for (int k = 1; k <= N + 1; ++k) sum_s += x[L.var(k, mpc::kS)];
  data.rest_progress_penalty = 0.0;
  const Eval off = evaluate(x);
  data.rest_progress_penalty = w;

  EXPECT_NEAR(on.f - off.f, w * sum_s, 1e-9);
  for (int i = 0; i < n; ++i) {
    const bool penalised = i % mpc::OcpLayout::kNodeVars == mpc::kS && i >= L.var(1, mpc::kS);
    EXPECT_NEAR(on.grad[i] - off.grad[i], penalised ? w : 0.0, 1e-12) << "variable " << i;
    std::vector<double> xp = x, xm = x;
    xp[i] += 1e-6;
    xm[i] -= 1e-6;
    EXPECT_NEAR(on.grad[i], (evaluate(xp).f - evaluate(xm).f) / 2e-6, 1e-5 * (1.0 + std::abs(on.grad[i])))
        << "variable " << i;
  }
  EXPECT_EQ(on.g, off.g);
  EXPECT_EQ(on.g_lower, off.g_lower);
  EXPECT_EQ(on.g_upper, off.g_upper);
  EXPECT_EQ(on.hessian, off.hessian);
}

}  // namespace
}  // namespace advroad
