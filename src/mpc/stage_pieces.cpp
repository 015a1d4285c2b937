#include "mpc/stage_pieces.hpp"

#include "mpc/path_limit_piece.hpp"

#include <algorithm>

namespace advroad::mpc {
namespace {

using Entries = std::vector<std::pair<int, int>>;

// ---------------------------------------------------------------------------------
// Trapezoid dynamics, x_{k+1} - x_k - Ts/2 (f(x_k, u_k) + f(x_{k+1}, u_k)) = 0.
// Variables: x_k (0..3), delta_k (4), a_k (5), x_{k+1} (6..9). Its derivatives are
// written out: the rows are sparse (dd does not depend on s, dv is linear) and the
// Hessian is assembled per node (see add_hessian).
// ---------------------------------------------------------------------------------
class TrapezoidDynamics final : public OcpPiece {
 public:
  const char* name() const override { return "trapezoid-dynamics"; }
  int rows() const override { return 4; }
  std::vector<VarRef> variables() const override {
    return {{0, kS}, {0, kD}, {0, kMu}, {0, kV}, {0, kDelta}, {0, kA}, {1, kS}, {1, kD}, {1, kMu}, {1, kV}};
  }
  std::vector<std::pair<int, int>> jacobian_entries() const override {
    Entries e;
    for (int i : {0, 1, 2, 3, 6, 7, 8, 9}) e.push_back({0, i});  // ds: x_k, x_{k+1}
    for (int i : {1, 2, 3, 7, 8, 9}) e.push_back({1, i});        // dd: x_k (d mu v), x_{k+1}
    for (int i : {0, 1, 2, 3, 4, 6, 7, 8, 9}) e.push_back({2, i});  // dmu: x_k, delta_k, x_{k+1}
    for (int i : {3, 5, 9}) e.push_back({3, i});                 // dv: v_k, a_k, v_{k+1}
    return e;
  }
  // The state blocks of x_k (entries 0..9) and x_{k+1} (10..19), then (delta_k, v_k),
  // (delta_k, delta_k), (v_{k+1}, delta_k).
  std::vector<std::pair<int, int>> hessian_entries() const override {
    Entries e;
    for (int block : {0, 6})
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j <= i; ++j) e.push_back({block + i, block + j});
    e.push_back({4, 3});
    e.push_back({4, 4});
    e.push_back({9, 4});
    return e;
  }

  void bounds(const PieceContext&, int, double* lower, double* upper) const override {
    std::fill(lower, lower + 4, 0.0);
    std::fill(upper, upper + 4, 0.0);
  }

  void residuals(const PieceContext& ctx, int k, const double* x, double* g) const override {
    const double* za = x + ctx.layout->var(k, 0);
    const double* zb = x + ctx.layout->var(k + 1, 0);
    const PathState<double> xa{za[kS], za[kD], za[kMu], za[kV]};
    const PathState<double> xb{zb[kS], zb[kD], zb[kMu], zb[kV]};
    const Input<double> u{za[kDelta], za[kA]};
    const PathState<double> r = trapezoid_residual(xa, xb, u, ctx.curvature[k].kappa, ctx.curvature[k + 1].kappa,
                                                   ctx.car->wheelbase, ctx.ts);
    g[0] = r.s;
    g[1] = r.d;
    g[2] = r.mu;
    g[3] = r.v;
  }

  void jacobian(const PieceContext& ctx, int k, const double* x, double* values) const override {
    const double h = ctx.ts / 2.0;
    const double wheelbase = ctx.car->wheelbase;
    std::array<double, 3> rates;
    Eigen::Matrix<double, 3, 5> JL, JR;
    const CurvatureSample& ca = ctx.curvature[k];
    const CurvatureSample& cb = ctx.curvature[k + 1];
    const double sa = ctx.node_s[k], sb = ctx.node_s[k + 1];
    value_and_jacobian<5, 3>([&](const auto& y) { return nonlinear_rates(y, ca, sa, wheelbase); },
                             half_point(ctx, x, k, k), rates, JL);
    value_and_jacobian<5, 3>([&](const auto& y) { return nonlinear_rates(y, cb, sb, wheelbase); },
                             half_point(ctx, x, k + 1, k), rates, JR);
    double* v = values;
    // ds row: x_k (s d mu v), x_{k+1} (s d mu v)
    *v++ = -1.0 - h * JL(0, 0);
    *v++ = -h * JL(0, 1);
    *v++ = -h * JL(0, 2);
    *v++ = -h * JL(0, 3);
    *v++ = 1.0 - h * JR(0, 0);
    *v++ = -h * JR(0, 1);
    *v++ = -h * JR(0, 2);
    *v++ = -h * JR(0, 3);
    // dd row: x_k (d mu v), x_{k+1} (d mu v)
    *v++ = -1.0 - h * JL(1, 1);
    *v++ = -h * JL(1, 2);
    *v++ = -h * JL(1, 3);
    *v++ = 1.0 - h * JR(1, 1);
    *v++ = -h * JR(1, 2);
    *v++ = -h * JR(1, 3);
    // dmu row: x_k (s d mu v), delta_k, x_{k+1} (s d mu v)
    *v++ = -h * JL(2, 0);
    *v++ = -h * JL(2, 1);
    *v++ = -1.0 - h * JL(2, 2);
    *v++ = -h * JL(2, 3);
    *v++ = -h * (JL(2, 4) + JR(2, 4));
    *v++ = -h * JR(2, 0);
    *v++ = -h * JR(2, 1);
    *v++ = 1.0 - h * JR(2, 2);
    *v++ = -h * JR(2, 3);
    // dv row: v_k, a_k, v_{k+1}
    *v++ = -1.0;
    *v++ = -ctx.ts;
    *v++ = 1.0;
  }

  // The second derivatives of the rates evaluated at node j: -Ts/2 times the
  // multiplier-weighted rates of the halves that touch it (the right half of stage
  // j-1 and the left half of stage j, each with its own delta). Over the node's state
  // (s, d, mu, v) the rates' second derivatives do not depend on delta (it enters only
  // through v tan(delta) / L, linear in v), so one Hessian over the state with the two
  // halves' multipliers summed serves both; each half then adds its (v, delta) and
  // (delta, delta) terms from a Hessian over (v, delta) alone. Compared with one
  // 5-variable Hessian per half: the same values (up to round-off), eval_h 9.4 -> 3.1 %
  // of a city run's CPU time (perf).
  void add_hessian(const PieceContext& ctx, const double* x, double, const RowMultipliers& lambda, const char*,
                   const HessianSink& sink) const override {
    const int N = ctx.layout->N;
    for (int node = 0; node <= N + 1; ++node) add_node_hessian(ctx, x, node, lambda, sink);
  }

 private:
  static HalfPoint half_point(const PieceContext& ctx, const double* x, int node, int stage) {
    const int b = ctx.layout->var(node, 0);
    return {x[b + kS], x[b + kD], x[b + kMu], x[b + kV], x[ctx.layout->var(stage, kDelta)]};
  }

  void add_node_hessian(const PieceContext& ctx, const double* x, int node, const RowMultipliers& lambda,
                        const HessianSink& sink) const {
    const int N = ctx.layout->N;
    const CurvatureSample& c = ctx.curvature[node];
    const double s_at = ctx.node_s[node];
    const double wheelbase = ctx.car->wheelbase;
    const double h = ctx.ts / 2.0;
    const double* z = x + ctx.layout->var(node, 0);
    const int first_stage = std::max(node - 1, 0), last_stage = std::min(node, N);
    // -Ts/2 lambda of each half's rate rows, and their sum over the halves.
    std::array<std::array<double, 3>, 2> half_w{};
    std::array<double, 3> w{0.0, 0.0, 0.0};
    for (int stage = first_stage; stage <= last_stage; ++stage)
      for (int i = 0; i < 3; ++i) {
        half_w[stage - first_stage][i] = -h * lambda.of(stage)[i];
        w[i] += half_w[stage - first_stage][i];
      }

    // Any delta gives the same state block; the first half's is used.
    const double delta_any = x[ctx.layout->var(first_stage, kDelta)];
    HessianMatrix<4> HS;
    hessian<4>(
        [&](const auto& y) -> ScalarOf<decltype(y)> {
          using T = ScalarOf<decltype(y)>;
          const auto r = nonlinear_rates<T>({y[0], y[1], y[2], y[3], T(delta_any)}, c, s_at, wheelbase);
          return w[0] * r[0] + w[1] * r[1] + w[2] * r[2];
        },
        {z[kS], z[kD], z[kMu], z[kV]}, HS);
    // The node's state block: entries 0..9 of stage `node`, or 10..19 of stage N for
    // the terminal node.
    const int block_stage = std::min(node, N), block = node <= N ? 0 : 10;
    for (int i = 0, e = block; i < 4; ++i)
      for (int j = 0; j <= i; ++j, ++e) sink.add(block_stage, e, HS(i, j));

    for (int stage = first_stage; stage <= last_stage; ++stage) {
      const std::array<double, 3>& wh = half_w[stage - first_stage];
      HessianMatrix<2> HV;  // (v, delta)
      hessian<2>(
          [&](const auto& y) -> ScalarOf<decltype(y)> {
            using T = ScalarOf<decltype(y)>;
            const auto r = nonlinear_rates<T>({T(z[kS]), T(z[kD]), T(z[kMu]), y[0], y[1]}, c, s_at, wheelbase);
            return wh[0] * r[0] + wh[1] * r[1] + wh[2] * r[2];
          },
          {z[kV], x[ctx.layout->var(stage, kDelta)]}, HV);
      const bool right = stage < node;  // the right half of stage node-1: (v_{k+1}, delta_k)
      sink.add(stage, right ? 22 : 20, HV(1, 0));
      sink.add(stage, 21, HV(1, 1));
    }
  }
};

// ---------------------------------------------------------------------------------
// Costs and constraints written once as templated functions (SmoothPiece).
// ---------------------------------------------------------------------------------

// q_d d^2 + q_mu mu^2 of x_k.
class TrackingCost final : public SmoothPiece<TrackingCost, 2, 0> {
 public:
  static constexpr bool kHasCost = true;
  static constexpr std::array<VarRef, 2> kVariables{{{0, kD}, {0, kMu}}};
  static constexpr std::array<std::pair<int, int>, 3> kHessianEntries{{{0, 0}, {1, 0}, {1, 1}}};
  const char* name() const override { return "tracking-cost"; }
  bool constant_hessian() const override { return true; }
  template <class T>
  T cost_of(const PieceContext& ctx, int, const std::array<T, 2>& y) const {
    return tracking_cost(y[0], y[1], *ctx.weights);
  }
};

// U(v_k): a_lat^2 + a^2 <= a_max^2, with the lateral comfort cost q_lat a_lat^2 over the
// same variables (v, delta, a).
class CombinedAcceleration final : public SmoothPiece<CombinedAcceleration, 3, 1> {
 public:
  static constexpr bool kHasCost = true;
  static constexpr std::array<VarRef, 3> kVariables{{{0, kV}, {0, kDelta}, {0, kA}}};
  // (a, v) and (a, delta) vanish: a enters only as a^2.
  static constexpr std::array<std::pair<int, int>, 4> kHessianEntries{{{0, 0}, {1, 0}, {1, 1}, {2, 2}}};
  const char* name() const override { return "combined-acceleration"; }
  void bounds(const PieceContext& ctx, int, double* lower, double* upper) const override {
    lower[0] = -kInfBound;
    upper[0] = ctx.accel_limit * ctx.accel_limit;
  }
  template <class T>
  T cost_of(const PieceContext& ctx, int, const std::array<T, 3>& y) const {
    return lateral_comfort_cost(y[0], y[1], *ctx.weights, ctx.car->wheelbase);
  }
  template <class T>
  std::array<T, 1> residuals_of(const PieceContext& ctx, int, const std::array<T, 3>& y) const {
    return {combined_accel_sq(y[0], y[1], y[2], ctx.car->wheelbase)};
  }
};

// q_long a_k^2.
class LongitudinalCost final : public SmoothPiece<LongitudinalCost, 1, 0> {
 public:
  static constexpr bool kHasCost = true;
  static constexpr std::array<VarRef, 1> kVariables{{{0, kA}}};
  static constexpr std::array<std::pair<int, int>, 1> kHessianEntries{{{0, 0}}};
  const char* name() const override { return "longitudinal-cost"; }
  bool constant_hessian() const override { return true; }
  template <class T>
  T cost_of(const PieceContext& ctx, int, const std::array<T, 1>& y) const {
    return longitudinal_comfort_cost(y[0], *ctx.weights);
  }
};

// q_ddelta (delta_k - delta_{k-1})^2 + q_da (a_k - a_{k-1})^2; u_{-1} = last applied.
class InputRateCost final : public SmoothPiece<InputRateCost, 4, 0> {
 public:
  static constexpr bool kHasCost = true;
  static constexpr std::array<VarRef, 4> kVariables{{{0, kDelta}, {0, kA}, {-1, kDelta}, {-1, kA}}};
  static constexpr std::array<std::pair<int, int>, 6> kHessianEntries{
      {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {2, 0}, {3, 1}}};
  const char* name() const override { return "input-rate-cost"; }
  bool constant_hessian() const override { return true; }
  template <class T>
  T cost_of(const PieceContext& ctx, int, const std::array<T, 4>& y) const {
    return input_rate_cost(y[0], y[1], y[2], y[3], *ctx.weights);
  }
};

// The four road rows of x_{k+1} (model/road_constraint.hpp) <= 0 over (d, mu); x_0 is
// the measurement and not constrained.
class RoadRows final : public SmoothPiece<RoadRows, 2, 4> {
 public:
  static constexpr bool kHasCost = false;
  static constexpr std::array<VarRef, 2> kVariables{{{1, kD}, {1, kMu}}};
  static constexpr std::array<std::pair<int, int>, 3> kHessianEntries{{{0, 0}, {1, 0}, {1, 1}}};
  const char* name() const override { return "road"; }
  const char* row_group() const override { return kRoadGroup; }
  void bounds(const PieceContext&, int, double* lower, double* upper) const override {
    std::fill(lower, lower + 4, -kInfBound);
    std::fill(upper, upper + 4, 0.0);
  }
  template <class T>
  std::array<T, 4> residuals_of(const PieceContext& ctx, int k, const std::array<T, 2>& y) const {
    const LaneWidths& lane = ctx.data->lanes[k + 1];
    return road_constraints(y[0], y[1], *ctx.car, lane.left, lane.right);
  }
};

}  // namespace

std::vector<std::unique_ptr<OcpPiece>> path_following_stage_pieces() {
  std::vector<std::unique_ptr<OcpPiece>> pieces;
  pieces.push_back(std::make_unique<TrapezoidDynamics>());
  pieces.push_back(std::make_unique<TrackingCost>());
  pieces.push_back(std::make_unique<CombinedAcceleration>());
  pieces.push_back(std::make_unique<LongitudinalCost>());
  pieces.push_back(std::make_unique<InputRateCost>());
  pieces.push_back(std::make_unique<RoadRows>());
  pieces.push_back(make_path_limit_piece());
  return pieces;
}

}  // namespace advroad::mpc
