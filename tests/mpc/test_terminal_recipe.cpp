// The recipe of docs/extending.md followed once: a terminal set with a constraint form
// of its own ("centre-disc": the car near the centre line, heading along it, below a
// speed cap at x_{N+1}), defined in this one file and registered from the test. Its
// piece's derivatives are checked through the assembler (central differences and
// Ipopt's derivative checker) and the controller drives with it.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "mpc/controller.hpp"
#include "mpc/nlp.hpp"
#include "mpc/terminal_set.hpp"
#include "ipopt_derivative_report.hpp"
#include "mpc_test_support.hpp"

namespace advroad {
namespace {

// --- 1. The constraint piece: one templated residual, derivatives by AutoDiff --------
// (d / r)^2 + (L mu / r)^2 <= 1 at x_{N+1}; the radius r is the piece's own parameter.
class CentreDiscRow final : public mpc::SmoothPiece<CentreDiscRow, 2, 1> {
 public:
  static constexpr bool kHasCost = false;
  static constexpr std::array<mpc::VarRef, 2> kVariables{{{0, mpc::kD}, {0, mpc::kMu}}};
  static constexpr std::array<std::pair<int, int>, 3> kHessianEntries{{{0, 0}, {1, 0}, {1, 1}}};
  explicit CentreDiscRow(double radius) : radius_(radius) {}
  const char* name() const override { return "centre-disc"; }
  mpc::PieceKind kind() const override { return mpc::PieceKind::terminal; }
  void bounds(const mpc::PieceContext&, int, double* lower, double* upper) const override {
    lower[0] = -mpc::kInfBound;
    upper[0] = 1.0;
  }
  template <class T>
  std::array<T, 1> residuals_of(const mpc::PieceContext& ctx, int, const std::array<T, 2>& y) const {
    const T d = y[0] / radius_;
    const T heading = ctx.car->wheelbase * y[1] / radius_;
    return {d * d + heading * heading};
  }

 private:
  double radius_;
};

// --- 2. The terminal set: constraint, speed bound, kmax policy, retry rule ----------
class CentreDiscTerminal final : public mpc::TerminalSet {
 public:
  static constexpr double kRadius = 0.4;  // [m]
  static constexpr double kSpeedCap = 8.0;  // [m/s]

  explicit CentreDiscTerminal(const mpc::TerminalSetup&) {}
  std::vector<std::unique_ptr<mpc::OcpPiece>> constraint_pieces() const override {
    std::vector<std::unique_ptr<mpc::OcpPiece>> pieces;
    pieces.push_back(std::make_unique<CentreDiscRow>(kRadius));
    return pieces;
  }
  // No curvature parameter: the same set every step.
  mpc::TerminalChoice choose(const mpc::TerminalContext&) override {
    mpc::TerminalChoice c;
    c.form = "centre-disc";
    c.v_bar = kSpeedCap;
    return c;
  }
  void apply(const mpc::TerminalChoice& choice, mpc::SolveData& data) const override {
    data.terminal_upper[mpc::kV] = choice.v_bar;
  }
  double speed_bound(const mpc::TerminalChoice& choice, double, const LaneWidths&) const override {
    return choice.v_bar;
  }
  // No retry rule (the default): a failed solve goes to the full-a_max retry and the
  // fallbacks.
};

// --- 3. The registration ------------------------------------------------------------
void register_centre_disc() {
  mpc::register_terminal_set("centre-disc", [](const mpc::TerminalSetup& setup) {
    return std::make_unique<CentreDiscTerminal>(setup);
  });
}

TEST(TerminalRecipe, RegisteredNameIsParsedAndListed) {
  register_centre_disc();
  EXPECT_EQ(terminal_name(parse_terminal("centre-disc")), "centre-disc");
  const std::vector<std::string> names = terminal_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "centre-disc"), names.end());
  EXPECT_EQ(names.front(), "none");  // the five of SPEC section 3 first
}

// The new piece's Jacobian row and its Hessian contribution through the assembler,
// against central differences of the assembled constraints and Lagrangian gradient.
TEST(TerminalRecipe, PieceDerivativesMatchCentralDifferencesThroughTheAssembler) {
  register_centre_disc();
  constexpr int N = 3;
  MpcConfig config;
  const VehicleParams car;
  const auto set = mpc::make_terminal_set("centre-disc", {&config, car, car, nullptr});
  Ipopt::SmartPtr<mpc::PathFollowingNlp> nlp =
      new mpc::PathFollowingNlp(N, 0.05, car, config.weights, set->constraint_pieces(), nullptr);
  const mpc_test::SineRoad road;
  auto& data = nlp->data();
  data.road = &road;
  for (auto& lane : data.lanes) lane = {1.6, 1.7};
  set->apply(set->choose({}), data);
  Ipopt::Index n, m, nj, nh;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp->get_nlp_info(n, m, nj, nh, style);
  // The new row is the last row, owned by the new piece.
  const auto owner = nlp->row_owner(nlp->layout().num_rows() - 1);  // the full layout's last row (m: the rows Ipopt sees)
  ASSERT_GE(owner.piece, 0);
  EXPECT_STREQ(nlp->piece(owner.piece).name(), "centre-disc");

  std::vector<Ipopt::Index> jr(nj), jc(nj), hr(nh), hc(nh);
  nlp->eval_jac_g(n, nullptr, false, m, nj, jr.data(), jc.data(), nullptr);
  nlp->eval_h(n, nullptr, false, 1.0, m, nullptr, false, nh, hr.data(), hc.data(), nullptr);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(n);
  const auto& L = nlp->layout();
  for (int k = 0; k <= N + 1; ++k) {
    x[L.var(k, mpc::kS)] = 5.0 + 0.5 * k;
    x[L.var(k, mpc::kD)] = 0.3 * u(rng);
    x[L.var(k, mpc::kMu)] = 0.1 * u(rng);
    x[L.var(k, mpc::kV)] = 7.0 + u(rng);
    if (k <= N) x[L.var(k, mpc::kDelta)] = 0.1 * u(rng), x[L.var(k, mpc::kA)] = u(rng);
  }
  std::vector<double> lambda(m, 0.0);
  lambda[m - 1] = 0.7;  // only the new row: its Hessian alone
  auto constraints = [&](const std::vector<double>& at) {
    std::vector<double> g(m);
    nlp->eval_g(n, at.data(), true, m, g.data());
    return g;
  };
  auto jacobian_row = [&](const std::vector<double>& at) {  // d g_{m-1} / dx
    std::vector<double> values(nj), row(n, 0.0);
    nlp->eval_jac_g(n, at.data(), true, m, nj, nullptr, nullptr, values.data());
    for (int e = 0; e < nj; ++e)
      if (jr[e] == m - 1) row[jc[e]] += values[e];
    return row;
  };
  std::vector<double> hv(nh);
  nlp->eval_h(n, x.data(), true, 0.0, m, lambda.data(), true, nh, nullptr, nullptr, hv.data());
  std::vector<std::vector<double>> H(n, std::vector<double>(n, 0.0));
  for (int e = 0; e < nh; ++e) H[hr[e]][hc[e]] = H[hc[e]][hr[e]] = hv[e];
  // Without the objective (factor 0), the Hessian is the trapezoid's (zero multipliers)
  // plus the new row's.
  const std::vector<double> row = jacobian_row(x);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6;
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    EXPECT_NEAR(row[i], (constraints(xp)[m - 1] - constraints(xm)[m - 1]) / (2 * h), 1e-6) << "column " << i;
    const std::vector<double> rp = jacobian_row(xp), rm = jacobian_row(xm);
    for (int c = 0; c < n; ++c)
      EXPECT_NEAR(H[c][i], lambda[m - 1] * (rp[c] - rm[c]) / (2 * h), 1e-5) << "hessian " << c << "," << i;
  }
}

TEST(TerminalRecipe, IpoptDerivativeCheckerReportsNoErrors) {
  register_centre_disc();
  const std::string report = mpc_test::ipopt_derivative_report(
      parse_terminal("centre-disc"), mpc_test::straight_then_bend(15.0, 30.0, 1.2, 100.0, 12.0));
  EXPECT_NE(report.find("No errors detected by derivative checker"), std::string::npos) << report.substr(0, 4000);
}

// The controller drives with the new set: every plan ends inside the disc.
TEST(TerminalRecipe, ControllerKeepsTerminalStatesInTheDisc) {
  register_centre_disc();
  MpcConfig config;
  config.terminal = parse_terminal("centre-disc");
  const VehicleParams car;
  MpcController controller(config, car);
  const auto road = mpc_test::straight_then_bend(60.0, 60.0, 0.8, 100.0, 10.0);
  PathState<double> x{0.0, 0.2, 0.0, 5.0};
  Input<double> last{0.0, 0.0};
  int solved = 0;
  for (int i = 0; i < 120; ++i) {
    const MpcStepResult r = controller.step(x, last, road);
    if (r.solved) {
      ++solved;
      const PathState<double>& t = r.plan_states.back();
      const double dn = t.d / CentreDiscTerminal::kRadius, mn = car.wheelbase * t.mu / CentreDiscTerminal::kRadius;
      EXPECT_LE(dn * dn + mn * mn, 1.0 + 1e-5) << "step " << i;
      EXPECT_LE(t.v, CentreDiscTerminal::kSpeedCap + 1e-5) << "step " << i;
    }
    last = r.input;
    x = mpc_test::kinematic_plant(x, r.input, road, car.wheelbase, config.ts);
  }
  EXPECT_GE(solved, 115);
}

}  // namespace
}  // namespace advroad
