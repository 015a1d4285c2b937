#include "mpc/envelope_stop_piece.hpp"

#include <algorithm>

namespace advroad::mpc {
namespace {

bool stop_line_on(const SolveData& data) { return data.stop_line_brake > 0.0; }

// v_{k+1}^2 - 2 b (stop_by - s_{k+1}) <= e_0 (envelope_stop_piece.hpp); the row 0 in
// (-inf, inf) where it is off.
class EnvelopeStopRow final : public SmoothPiece<EnvelopeStopRow, 2, 1> {
 public:
  static constexpr bool kHasCost = false;
  static constexpr std::array<VarRef, 2> kVariables{{{1, kS}, {1, kV}}};
  static constexpr std::array<std::pair<int, int>, 1> kHessianEntries{{{1, 1}}};
  const char* name() const override { return "envelope-stop"; }
  const char* row_group() const override { return kEnvelopeStopGroup; }
  void bounds(const PieceContext& ctx, int k, double* lower, double* upper) const override {
    lower[0] = -kInfBound;
    upper[0] = k + 1 > ctx.layout->N ? kInfBound : envelope_stop_excess(*ctx.data);
  }
  template <class T>
  std::array<T, 1> residuals_of(const PieceContext& ctx, int, const std::array<T, 2>& y) const {
    const SolveData& data = *ctx.data;
    if (!stop_line_on(data)) {
      T zero = y[1] * 0.0;
      return {zero};
    }
    T row = y[1] * y[1] - 2.0 * data.stop_line_brake * (data.stop_line_s - y[0]);
    return {row};
  }
};

}  // namespace

std::unique_ptr<OcpPiece> make_envelope_stop_piece() { return std::make_unique<EnvelopeStopRow>(); }

double envelope_stop_excess(const SolveData& data) {
  if (!stop_line_on(data)) return kInfBound;
  const PathState<double>& x0 = data.x0;
  return std::max(0.0, x0.v * x0.v - 2.0 * data.stop_line_brake * (data.stop_line_s - x0.s));
}

}  // namespace advroad::mpc
