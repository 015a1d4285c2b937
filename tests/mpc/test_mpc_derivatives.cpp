// Exact derivatives of the NLP against central finite differences, and Ipopt's own
// second-order derivative checker.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "model/vehicle.hpp"
#include "mpc/controller.hpp"
#include "mpc/nlp.hpp"
#include "mpc/path_limit_piece.hpp"
#include "mpc/stage_pieces.hpp"
#include "mpc/terminal_set.hpp"
#include "ipopt_derivative_report.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

using mpc::PathFollowingNlp;
using Matrix = std::vector<std::vector<double>>;

// A smooth stand-in for the network: positive inside a rounded Z_DD-like region.
auto toy_network() {
  return make_autodiff_terminal_function([](const auto& z, double kmax) {
    using T = std::decay_t<decltype(z[0])>;
    using std::tanh;
    const T margin = 1.0 - 4.0 * z[0] * z[0] - 25.0 * z[1] * z[1] - kmax * z[2] * z[2] / 1.6;
    return T(0.5 + 0.5 * tanh(margin));
  });
}

// A terminal set and the form of its choice (nndk-adaptive: the network's set or its
// Z_DD fallback); every piece of the NLP is exercised through the assembler.
struct Case {
  TerminalVariant variant;
  bool network = false;
  double accel_limit = 0.0;  // 0: the car's a_max; else the planning margin's
};

std::string case_name(const Case& c) {
  const bool zdd_of_nndk = c.variant == TerminalVariant::nndk_adaptive && !c.network;
  std::string name = terminal_name(c.variant) + (zdd_of_nndk ? "_zdd" : "") + (c.accel_limit > 0 ? "_margin" : "");
  for (char& ch : name)
    if (ch == '-') ch = '_';
  return name;
}

// gtest prints a parameter it cannot print as its bytes, padding included, and the
// test names CTest discovers carry that text: without this they would change from
// one build to the next.
void PrintTo(const Case& c, std::ostream* os) { *os << case_name(c); }

class NlpDerivatives : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const Case c = GetParam();
    std::shared_ptr<const SmoothTerminalFunction> network;
    if (c.variant == TerminalVariant::nndk_adaptive) network = toy_network();
    MpcWeights w;
    config_.terminal = c.variant;
    const VehicleParams plan_car = planning_car(car_, config_);
    // Kept by the fixture: the NLP's data may point into it (dd-envelope's V(s)).
    terminal_ = mpc::make_terminal_set(terminal_name(c.variant), {&config_, car_, plan_car, network});
    mpc::TerminalSet* terminal = terminal_.get();
    nlp_ = new PathFollowingNlp(N_, 0.05, car_, w, terminal->constraint_pieces(), network);
    auto& data = nlp_->data();
    data.road = &road_;
    data.accel_limit = c.accel_limit;
    data.u_prev = {0.05, -0.3};
    for (int k = 0; k < N_ + 2; ++k) data.lanes[k] = {1.5 + 0.05 * k, 1.8 - 0.03 * k};
    mpc::TerminalContext ctx;
    ctx.measured = {10.0, 0.1, 0.0, 8.0};
    ctx.road = &road_;
    mpc::TerminalChoice choice = terminal->choose(ctx);
    if (!c.network && choice.network) choice = *terminal->retry(choice);  // nndk's Z_DD fallback
    if (c.network && !choice.network) choice.form = "network", choice.network = true;
    choice.kmax = 0.03;
    choice.v_bar = 15;
    terminal->apply(choice, data);
    // A braking leader ahead (and a stop line behind its stopping point): the
    // path-limit rows of nodes within reach of x0 join the NLP.
    data.x0 = {10.0, 0.1, 0.0, 8.0};
    data.path_limit = {.leader_s = 11.5, .leader_v = 6.0, .leader_b = 8.0, .stop_s = 12.9};
    nlp_->screen_path_limit_rows();
    nlp_->get_nlp_info(n_, m_, nnz_j_, nnz_h_, style_);
    jr_.resize(nnz_j_), jc_.resize(nnz_j_), hr_.resize(nnz_h_), hc_.resize(nnz_h_);
    nlp_->eval_jac_g(n_, nullptr, false, m_, nnz_j_, jr_.data(), jc_.data(), nullptr);
    nlp_->eval_h(n_, nullptr, false, 1.0, m_, nullptr, false, nnz_h_, hr_.data(), hc_.data(), nullptr);
  }

  std::vector<double> random_point(std::mt19937& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> x(n_);
    const auto& L = nlp_->layout();
    for (int k = 0; k < N_ + 2; ++k) {
      x[L.var(k, mpc::kS)] = 10.0 + 0.6 * k + 0.3 * u(rng);
      x[L.var(k, mpc::kD)] = 0.6 * u(rng);
      x[L.var(k, mpc::kMu)] = 0.15 * u(rng);
      x[L.var(k, mpc::kV)] = 8.0 + 5.0 * u(rng);
      if (k <= N_) {
        x[L.var(k, mpc::kDelta)] = 0.3 * u(rng);
        x[L.var(k, mpc::kA)] = 1.2 * u(rng);
      }
    }
    return x;
  }

  std::vector<double> gradient(const std::vector<double>& x) {
    std::vector<double> g(n_);
    nlp_->eval_grad_f(n_, x.data(), true, g.data());
    return g;
  }
  double objective(const std::vector<double>& x) {
    double f = 0;
    nlp_->eval_f(n_, x.data(), true, f);
    return f;
  }
  std::vector<double> constraints(const std::vector<double>& x) {
    std::vector<double> g(m_);
    nlp_->eval_g(n_, x.data(), true, m_, g.data());
    return g;
  }
  Matrix jacobian(const std::vector<double>& x) {
    std::vector<double> values(nnz_j_);
    nlp_->eval_jac_g(n_, x.data(), true, m_, nnz_j_, nullptr, nullptr, values.data());
    Matrix J(m_, std::vector<double>(n_, 0.0));
    for (int e = 0; e < nnz_j_; ++e) J[jr_[e]][jc_[e]] += values[e];
    return J;
  }
  // grad of sigma f + lambda^T g
  std::vector<double> lagrangian_gradient(const std::vector<double>& x, double sigma, const std::vector<double>& lam) {
    std::vector<double> g = gradient(x);
    for (double& v : g) v *= sigma;
    const Matrix J = jacobian(x);
    for (int r = 0; r < m_; ++r)
      for (int c = 0; c < n_; ++c) g[c] += lam[r] * J[r][c];
    return g;
  }
  Matrix hessian(const std::vector<double>& x, double sigma, const std::vector<double>& lam) {
    std::vector<double> values(nnz_h_);
    nlp_->eval_h(n_, x.data(), true, sigma, m_, lam.data(), true, nnz_h_, nullptr, nullptr, values.data());
    Matrix H(n_, std::vector<double>(n_, 0.0));
    for (int e = 0; e < nnz_h_; ++e) {
      H[hr_[e]][hc_[e]] += values[e];
      if (hr_[e] != hc_[e]) H[hc_[e]][hr_[e]] += values[e];
    }
    return H;
  }

  static void expect_close(double exact, double fd, const std::string& what) {
    EXPECT_NEAR(exact, fd, 1e-5 * (1.0 + std::abs(fd))) << what;
  }

  static constexpr int N_ = 4;
  MpcConfig config_;
  VehicleParams car_;
  mpc_test::SineRoad road_;
  std::unique_ptr<mpc::TerminalSet> terminal_;
  Ipopt::SmartPtr<PathFollowingNlp> nlp_;
  Ipopt::Index n_ = 0, m_ = 0, nnz_j_ = 0, nnz_h_ = 0;
  Ipopt::TNLP::IndexStyleEnum style_;
  std::vector<Ipopt::Index> jr_, jc_, hr_, hc_;
};

TEST_P(NlpDerivatives, StructureHasNoDuplicatesAndIsLowerTriangular) {
  std::set<std::pair<int, int>> jac, hess;
  for (int e = 0; e < nnz_j_; ++e) EXPECT_TRUE(jac.insert({jr_[e], jc_[e]}).second) << "duplicate Jacobian entry";
  for (int e = 0; e < nnz_h_; ++e) {
    EXPECT_GE(hr_[e], hc_[e]);
    EXPECT_TRUE(hess.insert({hr_[e], hc_[e]}).second) << "duplicate Hessian entry";
  }
}

TEST_P(NlpDerivatives, MatchCentralDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    const std::vector<double> x = random_point(rng);
    std::vector<double> lam(m_);
    for (double& l : lam) l = u(rng);
    const double sigma = 0.5 + 0.5 * u(rng);

    const std::vector<double> grad = gradient(x);
    const Matrix J = jacobian(x);
    const Matrix H = hessian(x, sigma, lam);
    for (int i = 0; i < n_; ++i) {
      const double h = 1e-6 * (1.0 + std::abs(x[i]));
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      expect_close(grad[i], (objective(xp) - objective(xm)) / (2 * h), "gradient " + std::to_string(i));
      const std::vector<double> gp = constraints(xp), gm = constraints(xm);
      for (int r = 0; r < m_; ++r)
        expect_close(J[r][i], (gp[r] - gm[r]) / (2 * h),
                     "jacobian row " + std::to_string(r) + " col " + std::to_string(i));
      const double hh = 1e-5 * (1.0 + std::abs(x[i]));
      std::vector<double> xhp = x, xhm = x;
      xhp[i] += hh;
      xhm[i] -= hh;
      const std::vector<double> lp = lagrangian_gradient(xhp, sigma, lam), lm = lagrangian_gradient(xhm, sigma, lam);
      for (int c = 0; c < n_; ++c)
        expect_close(H[c][i], (lp[c] - lm[c]) / (2 * hh),
                     "hessian " + std::to_string(c) + "," + std::to_string(i));
    }
  }
}

// The path-limit rows: s_{k+1} <= limit(t_{k+1}) for the nodes the limit is within
// reach of; none without a limit.
TEST_P(NlpDerivatives, PathLimitRowsBoundTheNodesWithinReach) {
  ASSERT_GT(nlp_->active_path_limit_nodes(), 0);
  std::vector<double> x_l(n_), x_u(n_), g_l(nlp_->layout().num_rows()), g_u(nlp_->layout().num_rows());
  nlp_->bounds(x_l.data(), x_u.data(), g_l.data(), g_u.data());
  const mpc::PathLimit& limit = nlp_->data().path_limit;
  int bounded = 0;
  for (int row = 0; row < nlp_->layout().num_rows(); ++row) {
    const auto owner = nlp_->row_owner(row);
    if (std::string(nlp_->piece(owner.piece).row_group()) != mpc::kPathLimitGroup) continue;
    EXPECT_DOUBLE_EQ(g_u[row], limit.at((owner.instance + 1) * 0.05));
    bounded += nlp_->row_active(row);
  }
  EXPECT_EQ(bounded, nlp_->active_path_limit_nodes());
  // A terminal bound on s at or below the limit implies the rows: s does not decrease
  // along a plan: only the rows whose limit lies below it stay.
  ASSERT_EQ(bounded, N_ + 1);
  auto& data = nlp_->data();
  const double terminal_s = data.terminal_upper[mpc::kS];
  data.terminal_upper[mpc::kS] = limit.at(0.15);
  nlp_->screen_path_limit_rows();
  EXPECT_EQ(nlp_->active_path_limit_nodes(), 2);  // t = 0.05, 0.1 s
  data.terminal_upper[mpc::kS] = terminal_s;
  nlp_->screen_path_limit_rows();
  EXPECT_EQ(nlp_->active_path_limit_nodes(), bounded);
  nlp_->data().path_limit = {};
  EXPECT_TRUE(nlp_->screen_path_limit_rows());
  EXPECT_EQ(nlp_->active_path_limit_nodes(), 0);
}

TEST_P(NlpDerivatives, RoadScreeningDropsAndRestoresRows) {
  std::mt19937 rng(3);
  std::vector<double> x = random_point(rng);
  const auto& L = nlp_->layout();
  for (int k = 0; k < N_ + 2; ++k) x[L.var(k, mpc::kD)] = 0.0, x[L.var(k, mpc::kMu)] = 0.0;
  EXPECT_TRUE(nlp_->screen_road_rows(x.data(), 0.3));  // centred: every node screened out
  EXPECT_EQ(nlp_->active_road_nodes(), 0);
  Ipopt::Index n, m, nj, nh;
  nlp_->get_nlp_info(n, m, nj, nh, style_);
  EXPECT_EQ(m, m_ - 4 * (N_ + 1));
  EXPECT_EQ(nj, nnz_j_ - 8 * (N_ + 1));
  // Node 2 at the left edge: its rows (and its neighbours') come back.
  x[L.var(2, mpc::kD)] = nlp_->data().lanes[2].left;
  EXPECT_GT(nlp_->violation(x.data()), 0.5);  // omitted rows still count as violated
  EXPECT_GT(nlp_->activate_violated_road_rows(x.data(), 0.01), 0);
  EXPECT_GE(nlp_->active_road_nodes(), 3);
  nlp_->get_nlp_info(n, m, nj, nh, style_);
  EXPECT_EQ(m, m_ - 4 * (N_ + 1 - nlp_->active_road_nodes()));
  nlp_->screen_road_rows(x.data(), 0.0);
  EXPECT_EQ(nlp_->active_road_nodes(), N_ + 1);  // margin 0: all rows
}

// With some road rows screened out, what Ipopt sees is exactly the full problem's
// remaining rows: same constraint values, Jacobian rows and Lagrangian Hessian (with
// zero multipliers for the omitted rows).
TEST_P(NlpDerivatives, ScreenedProblemIsTheFullProblemWithoutTheOmittedRows) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x = random_point(rng);
  const auto& layout = nlp_->layout();
  for (int k = 0; k < N_ + 2; ++k) {  // even nodes centred (screened out), odd ones near the left edge
    x[layout.var(k, mpc::kD)] = k % 2 == 0 ? 0.0 : 0.5;
    x[layout.var(k, mpc::kMu)] = k % 2 == 0 ? 0.0 : 0.1;
  }
  std::vector<double> lam_full(m_);
  for (double& l : lam_full) l = u(rng);
  const Matrix J_full = jacobian(x);
  const std::vector<double> g_full = constraints(x);

  // The rows in the problem before the road screening (the fixture's m_ rows; rows of
  // other groups may be out already, as dd-envelope's inner stop line is by default).
  std::vector<char> was_active(layout.num_rows());
  for (int row = 0; row < layout.num_rows(); ++row) was_active[row] = nlp_->row_active(row);
  nlp_->screen_road_rows(x.data(), 0.5);  // keeps the nodes that are closer than 0.5 m to an edge
  ASSERT_GT(nlp_->active_road_nodes(), 0);
  ASSERT_LT(nlp_->active_road_nodes(), N_ + 1);
  Ipopt::Index n, m, nj, nh;
  nlp_->get_nlp_info(n, m, nj, nh, style_);
  // The kept rows, in order, as indices among the m_ rows before: every row but the
  // omitted nodes' road rows.
  std::vector<int> kept;
  for (int row = 0, index = 0; row < layout.num_rows(); ++row) {
    if (!was_active[row]) continue;
    const auto owner = nlp_->row_owner(row);
    const bool road = std::string(nlp_->piece(owner.piece).row_group()) == mpc::kRoadGroup;
    if (!road || nlp_->road_margin(x.data(), owner.instance + 1) < 0.5) kept.push_back(index);
    ++index;
  }
  ASSERT_EQ(static_cast<int>(kept.size()), m);
  std::vector<double> g(m), lam(m), jv(nj);
  std::vector<Ipopt::Index> ir(nj), jc(nj);
  nlp_->eval_g(n, x.data(), true, m, g.data());
  nlp_->eval_jac_g(n, x.data(), true, m, nj, ir.data(), jc.data(), nullptr);
  nlp_->eval_jac_g(n, x.data(), true, m, nj, nullptr, nullptr, jv.data());
  Matrix J(m, std::vector<double>(n_, 0.0));
  for (int e = 0; e < nj; ++e) J[ir[e]][jc[e]] += jv[e];
  std::vector<double> lam_expanded(m_, 0.0);
  for (int r = 0; r < m; ++r) {
    EXPECT_DOUBLE_EQ(g[r], g_full[kept[r]]);
    for (int c = 0; c < n_; ++c) EXPECT_DOUBLE_EQ(J[r][c], J_full[kept[r]][c]);
    lam[r] = lam_full[kept[r]];
    lam_expanded[kept[r]] = lam[r];
  }
  std::vector<double> hv(nh);
  nlp_->eval_h(n, x.data(), true, 0.7, m, lam.data(), true, nh, nullptr, nullptr, hv.data());
  nlp_->screen_road_rows(x.data(), 0.0);
  const Matrix H_full = hessian(x, 0.7, lam_expanded);
  for (int e = 0; e < nh; ++e) EXPECT_NEAR(hv[e], H_full[hr_[e]][hc_[e]], 1e-12 * (1 + std::abs(hv[e])));
}

INSTANTIATE_TEST_SUITE_P(Variants, NlpDerivatives,
                         ::testing::Values(Case{TerminalVariant::none},
                                           Case{TerminalVariant::zero_velocity},
                                           Case{TerminalVariant::dd_fixed},
                                           Case{TerminalVariant::dd_adaptive},
                                           Case{TerminalVariant::nndk_adaptive, true},
                                           Case{TerminalVariant::nndk_adaptive, false},
                                           Case{TerminalVariant::dd_adaptive, false, 1.3},
                                           Case{TerminalVariant::nndk_adaptive, true, 1.3},
                                           Case{TerminalVariant{"dd-envelope"}}),
                         [](const ::testing::TestParamInfo<Case>& info) { return case_name(info.param); });

TEST(IpoptDerivativeChecker, ReportsNoErrors) {
  for (TerminalVariant variant : {TerminalVariant::dd_adaptive, TerminalVariant::nndk_adaptive}) {
    const std::string report = mpc_test::ipopt_derivative_report(
        variant, mpc_test::straight_then_bend(15.0, 30.0, 1.2, 100.0, 12.0), toy_network());
    EXPECT_NE(report.find("Starting derivative checker for second derivatives"), std::string::npos)
        << terminal_name(variant) << ":\n" << report.substr(0, 2000);
    EXPECT_NE(report.find("No errors detected by derivative checker"), std::string::npos)
        << terminal_name(variant) << ":\n" << report.substr(0, 4000);
    EXPECT_EQ(report.find("Derivative checker detected"), std::string::npos) << terminal_name(variant);
  }
}

}  // namespace
}  // namespace advroad
