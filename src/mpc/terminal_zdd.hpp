#pragma once
// Z_DD, the discriminating domain of SPEC section 5, as a terminal set: mu_{N+1} = 0,
// |d_{N+1}| within the lane less half the car's width, v_{N+1} <= min(v_bar,
// sqrt(a_max (1 - |d kmax|) / kmax)) (the two speed rows). Its kmax policy: Algorithm
// 1's look-ahead window from the previous plan's terminal state, kmax the largest
// curvature in it (dd-adaptive, smoothed by KmaxFilter) or on the whole road
// (dd-fixed), v_bar the smallest limit in it, both relaxed to what the horizon can
// still reach (relax_terminal_speed). nndk-adaptive builds on the same policy.
#include "mpc/adaptive_kmax.hpp"
#include "mpc/terminal_set.hpp"

namespace advroad::mpc {

class ZddTerminal : public TerminalSet {
 public:
  // whole_road: kmax is the largest curvature of the whole road (dd-fixed).
  ZddTerminal(const TerminalSetup& setup, bool whole_road);

  std::vector<std::unique_ptr<OcpPiece>> constraint_pieces() const override;
  TerminalChoice choose(const TerminalContext& ctx) override { return zdd_choice(ctx); }
  void apply(const TerminalChoice& choice, SolveData& data) const override { apply_zdd(choice, data); }
  double speed_bound(const TerminalChoice& choice, double d, const LaneWidths& lane) const override;
  void reset() override { kmax_filter_.reset(); }

  static constexpr std::string_view kForm = "zdd";

 protected:
  TerminalChoice zdd_choice(const TerminalContext& ctx);
  void apply_zdd(const TerminalChoice& choice, SolveData& data) const;
  const TerminalSetup& setup() const { return setup_; }
  // Algorithm 1's window of the last zdd_choice.
  const LookaheadWindow& window() const { return window_; }

 private:
  void relax_terminal_speed(TerminalChoice& c, const TerminalContext& ctx) const;

  TerminalSetup setup_;
  bool whole_road_;
  KmaxFilter kmax_filter_;
  LookaheadWindow window_;
};

}  // namespace advroad::mpc
