#include "mpc/rest_progress_piece.hpp"

namespace advroad::mpc {
namespace {

// w s_{k+1} of stage k = 0..N (rest_progress_piece.hpp); linear, so its Hessian is 0.
class RestProgressCost final : public SmoothPiece<RestProgressCost, 1, 0> {
 public:
  static constexpr bool kHasCost = true;
  static constexpr std::array<VarRef, 1> kVariables{{{1, kS}}};
  static constexpr std::array<std::pair<int, int>, 0> kHessianEntries{};
  const char* name() const override { return "rest-progress-cost"; }
  bool constant_hessian() const override { return true; }
  template <class T>
  T cost_of(const PieceContext& ctx, int, const std::array<T, 1>& y) const {
    return ctx.data->rest_progress_penalty * y[0];
  }
};

}  // namespace

std::unique_ptr<OcpPiece> make_rest_progress_piece() { return std::make_unique<RestProgressCost>(); }

}  // namespace advroad::mpc
