#include "mpc/terminal_pieces.hpp"

#include <cmath>

namespace advroad::mpc {
namespace {

class TerminalCost final : public SmoothPiece<TerminalCost, 3, 0> {
 public:
  static constexpr bool kHasCost = true;
  static constexpr std::array<VarRef, 3> kVariables{{{0, kS}, {0, kD}, {0, kMu}}};
  static constexpr std::array<std::pair<int, int>, 6> kHessianEntries{
      {{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}, {2, 2}}};
  const char* name() const override { return "terminal-cost"; }
  PieceKind kind() const override { return PieceKind::terminal; }
  bool constant_hessian() const override { return true; }
  template <class T>
  T cost_of(const PieceContext& ctx, int, const std::array<T, 3>& y) const {
    return terminal_cost(y[0], y[1], y[2], *ctx.weights);
  }
};

class ZddSpeedRows final : public SmoothPiece<ZddSpeedRows, 2, 2> {
 public:
  static constexpr bool kHasCost = false;
  static constexpr std::array<VarRef, 2> kVariables{{{0, kD}, {0, kV}}};
  static constexpr std::array<std::pair<int, int>, 3> kHessianEntries{{{0, 0}, {1, 0}, {1, 1}}};
  const char* name() const override { return "zdd-speed-rows"; }
  PieceKind kind() const override { return PieceKind::terminal; }
  void bounds(const PieceContext&, int, double* lower, double* upper) const override {
    lower[0] = lower[1] = -kInfBound;
    upper[0] = upper[1] = 0.0;
  }
  template <class T>
  std::array<T, 2> residuals_of(const PieceContext& ctx, int, const std::array<T, 2>& y) const {
    return dd_speed_rows(y[0], y[1], ctx.data->zdd_kmax, ctx.accel_limit);
  }
};

// The network provides its own exact derivatives (SmoothTerminalFunction).
class NetworkRow final : public OcpPiece {
 public:
  const char* name() const override { return "network-row"; }
  PieceKind kind() const override { return PieceKind::terminal; }
  int rows() const override { return 1; }
  std::vector<VarRef> variables() const override { return {{0, kD}, {0, kMu}, {0, kV}}; }
  std::vector<std::pair<int, int>> jacobian_entries() const override { return {{0, 0}, {0, 1}, {0, 2}}; }
  std::vector<std::pair<int, int>> hessian_entries() const override {
    return {{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}, {2, 2}};
  }
  void bounds(const PieceContext& ctx, int, double* lower, double* upper) const override {
    // Inactive (Z_DD fallback): the row evaluates to 0, strictly inside [-1, 1].
    const bool on = active(ctx);
    lower[0] = on ? ctx.data->nn_cutoff : -1.0;
    upper[0] = on ? kInfBound : 1.0;
  }
  void residuals(const PieceContext& ctx, int, const double* x, double* g) const override {
    g[0] = active(ctx) ? value(ctx, x, nullptr, nullptr) : 0.0;
  }
  void jacobian(const PieceContext& ctx, int, const double* x, double* values) const override {
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    if (active(ctx)) value(ctx, x, &grad, nullptr);
    for (int i = 0; i < 3; ++i) values[i] = grad(i);
  }
  void add_hessian(const PieceContext& ctx, const double* x, double, const RowMultipliers& lambda, const char*,
                   const HessianSink& sink) const override {
    if (!active(ctx)) return;
    Eigen::Matrix3d HN;
    value(ctx, x, nullptr, &HN);
    const double lam = lambda.of(0)[0];
    for (int i = 0, e = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j, ++e) sink.add(0, e, lam * HN(i, j));
  }

 private:
  static bool active(const PieceContext& ctx) { return ctx.data->network_on; }

  // The network learnt the kernel of U(v) with the car's a_max. For a_max' = f a_max
  // the kernel is, up to the discrete-time input grid of the kernel game, the same set
  // with speeds scaled by sqrt(f) (time scaled by 1/sqrt(f): the same paths, every
  // acceleration times f), so the row is h(d, mu, v / sqrt(f)); f = 1 is the network
  // as is.
  static double value(const PieceContext& ctx, const double* x, Eigen::Vector3d* gradient,
                      Eigen::Matrix3d* hessian) {
    const double* zt = x + ctx.layout->var(ctx.layout->N + 1, 0);
    const double scale = std::sqrt(ctx.car->a_comb_max / ctx.accel_limit);
    const double h = ctx.network->evaluate({zt[kD], zt[kMu], zt[kV] * scale}, ctx.data->network_kmax, gradient, hessian);
    if (gradient) (*gradient)(2) *= scale;
    if (hessian) {
      hessian->row(2) *= scale;
      hessian->col(2) *= scale;
    }
    return h;
  }
};

}  // namespace

std::unique_ptr<OcpPiece> make_terminal_cost_piece() { return std::make_unique<TerminalCost>(); }
std::unique_ptr<OcpPiece> make_zdd_speed_rows_piece() { return std::make_unique<ZddSpeedRows>(); }
std::unique_ptr<OcpPiece> make_network_row_piece() { return std::make_unique<NetworkRow>(); }

}  // namespace advroad::mpc
