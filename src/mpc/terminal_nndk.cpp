// nndk-adaptive (SPEC section 5): the network's set h_nn(x_{N+1}; kmax) >= cutoff with
// Z_DD's speed cap, Z_DD itself where the network does not apply. The network's kmax
// range and cut-off come from its model file.
#include <algorithm>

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

  // Raising kmax to the network's range is conservative; above it, Z_DD. A relaxed
  // terminal set (see relax_terminal_speed) is always Z_DD: the relaxation is a Z_DD
  // speed bound.
  TerminalChoice choose(const TerminalContext& ctx) override {
    TerminalChoice c = zdd_choice(ctx);
    const SmoothTerminalFunction& net = *setup().network;
    if (c.kmax_used <= net.kmax_max() && !c.capped) {
      c.form = kNetworkForm;
      c.network = true;
      c.kmax = std::max(c.kmax_used, net.kmax_min());
    }
    return c;
  }

  void apply(const TerminalChoice& choice, SolveData& data) const override {
    if (!choice.network) return apply_zdd(choice, data);
    data.network_on = true;
    data.network_kmax = choice.kmax;
    data.nn_cutoff = setup().network->cutoff();
    data.terminal_upper[kV] = std::max(0.0, choice.v_bar);  // the kernel's speed cap, as in Z_DD
  }

  double speed_bound(const TerminalChoice& choice, double d, const LaneWidths& lane) const override {
    return choice.network ? TerminalSet::speed_bound(choice, d, lane) : ZddTerminal::speed_bound(choice, d, lane);
  }

  // The network's set may be out of reach where Z_DD is not (it is no discriminating
  // domain for this lane, or the kmax rose): the same step again with Z_DD.
  std::optional<TerminalChoice> retry(const TerminalChoice& failed) const override {
    if (!failed.network) return std::nullopt;
    TerminalChoice zdd = failed;
    zdd.form = kForm;
    zdd.network = false;
    zdd.kmax = zdd.kmax_used;
    return zdd;
  }
};

}  // namespace

std::unique_ptr<TerminalSet> make_nndk_adaptive_terminal(const TerminalSetup& setup) {
  return std::make_unique<NndkAdaptiveTerminal>(setup);
}

}  // namespace advroad::mpc
