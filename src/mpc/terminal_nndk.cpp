// nndk-adaptive (SPEC section 5): the network's set h_nn(x_{N+1}; kmax) >= cutoff with
// Z_DD's speed cap and d_{N+1} inside the trained lane; Z_DD where the network does not
// apply (nndk_network_use: kmax above the model's range, a lane ahead narrower than the
// trained one, a relaxed set), with the band of the narrowest lane ahead, as
// dd-envelope's Z_DD part. The network's kmax range, lane and cut-off come from its
// model file.
#include <algorithm>

#include "mpc/nndk_terminal.hpp"
#include "mpc/terminal_pieces.hpp"
#include "mpc/terminal_zdd.hpp"

namespace advroad::mpc {
namespace {

class NndkAdaptiveTerminal final : public ZddTerminal {
 public:
  explicit NndkAdaptiveTerminal(const TerminalSetup& setup) : ZddTerminal(setup, false) {}

  static constexpr std::string_view kNetworkForm = "network";

  std::vector<std::unique_ptr<OcpPiece>> constraint_pieces() const override {
    std::vector<std::unique_ptr<OcpPiece>> pieces = ZddTerminal::constraint_pieces();
    pieces.push_back(make_network_row_piece());
    return pieces;
  }

  // Z_DD's policy (Algorithm 1, relaxation), then the network where it applies. A
  // relaxed terminal set is always Z_DD: the relaxation is a Z_DD speed bound.
  TerminalChoice choose(const TerminalContext& ctx) override {
    TerminalChoice c = zdd_choice(ctx);
    lane_ahead_ = narrowest_lane(*ctx.road, window(), setup().config->speed_limit_sample_step);
    const NetworkUse use = nndk_network_use(*setup().network, c.kmax_used, lane_ahead_, setup().car.half_width(), c.capped);
    c.network_fallback = use.fallback;
    if (use.fallback == NetworkFallback::none) {
      c.form = kNetworkForm;
      c.network = true;
      c.kmax = use.kmax;
    }
    return c;
  }

  void apply(const TerminalChoice& choice, SolveData& data) const override {
    const double half_width = setup().car.half_width();
    if (!choice.network) {
      apply_zdd(choice, data);
      data.terminal_lower[kD] = std::max(data.terminal_lower[kD], std::min(0.0, -(lane_ahead_.right - half_width)));
      data.terminal_upper[kD] = std::min(data.terminal_upper[kD], std::max(0.0, lane_ahead_.left - half_width));
      return;
    }
    data.network_on = true;
    data.network_kmax = choice.kmax;
    data.nn_cutoff = setup().network->cutoff();
    data.terminal_lower[kD] = setup().network->d_min();
    data.terminal_upper[kD] = setup().network->d_max();
    data.terminal_upper[kV] = std::max(0.0, choice.v_bar);  // the kernel's speed cap, as in Z_DD
  }

  double speed_bound(const TerminalChoice& choice, double d, const LaneWidths& lane) const override {
    return choice.network ? TerminalSet::speed_bound(choice, d, lane) : ZddTerminal::speed_bound(choice, d, lane);
  }

  // The network's set may be out of reach where Z_DD is not (the kmax rose): the same
  // step again with Z_DD.
  std::optional<TerminalChoice> retry(const TerminalChoice& failed) const override {
    if (!failed.network) return std::nullopt;
    TerminalChoice zdd = failed;
    zdd.form = kForm;
    zdd.network = false;
    zdd.network_fallback = NetworkFallback::solve_failed;
    zdd.kmax = zdd.kmax_used;
    return zdd;
  }

 private:
  LaneWidths lane_ahead_{0.0, 0.0};  // the narrowest lane over the last choice's window
};

}  // namespace

std::unique_ptr<TerminalSet> make_nndk_adaptive_terminal(const TerminalSetup& setup) {
  return std::make_unique<NndkAdaptiveTerminal>(setup);
}

}  // namespace advroad::mpc
