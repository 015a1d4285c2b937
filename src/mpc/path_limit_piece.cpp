#include "mpc/path_limit_piece.hpp"

#include <algorithm>
#include <cmath>

namespace advroad::mpc {
namespace {

// s_{k+1} <= limit(t_{k+1}): one row over s_{k+1}, its bound from SolveData.
class PathLimitRow final : public SmoothPiece<PathLimitRow, 1, 1> {
 public:
  static constexpr bool kHasCost = false;
  static constexpr std::array<VarRef, 1> kVariables{{{1, kS}}};
  static constexpr std::array<std::pair<int, int>, 0> kHessianEntries{};  // linear
  const char* name() const override { return "path-limit"; }
  const char* row_group() const override { return kPathLimitGroup; }
  void bounds(const PieceContext& ctx, int k, double* lower, double* upper) const override {
    const double limit = ctx.data->path_limit.at((k + 1) * ctx.ts);
    lower[0] = -kInfBound;
    upper[0] = std::isfinite(limit) ? limit : kInfBound;
  }
  void add_hessian(const PieceContext&, const double*, double, const RowMultipliers&, const char*,
                   const HessianSink&) const override {}
  template <class T>
  std::array<T, 1> residuals_of(const PieceContext&, int, const std::array<T, 1>& y) const {
    return {y[0]};
  }
};

}  // namespace

std::unique_ptr<OcpPiece> make_path_limit_piece() { return std::make_unique<PathLimitRow>(); }

double reachable_s(double s0, double v0, double accel_limit, double t) {
  return s0 + 2.0 * (std::max(v0, 0.0) * t + 0.5 * accel_limit * t * t) + 1.0;
}

}  // namespace advroad::mpc
