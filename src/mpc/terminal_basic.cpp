// The terminal sets without a curvature parameter: none (x_{N+1} free) and
// zero-velocity (v_{N+1} = 0, the car stopped: trivially invariant).
#include "mpc/terminal_set.hpp"

namespace advroad::mpc {
namespace {

class NoTerminal final : public TerminalSet {
 public:
  explicit NoTerminal(const TerminalSetup& setup) : v_cap_(setup.car.v_cap) {}
  TerminalChoice choose(const TerminalContext&) override {
    TerminalChoice c;
    c.form = "none";
    c.v_bar = v_cap_;
    return c;
  }
  void apply(const TerminalChoice&, SolveData&) const override {}

 private:
  double v_cap_;
};

class ZeroVelocityTerminal final : public TerminalSet {
 public:
  explicit ZeroVelocityTerminal(const TerminalSetup& setup) : v_cap_(setup.car.v_cap) {}
  TerminalChoice choose(const TerminalContext&) override {
    TerminalChoice c;
    c.form = "zero-velocity";
    c.v_bar = v_cap_;
    return c;
  }
  void apply(const TerminalChoice&, SolveData& data) const override {
    data.terminal_lower[kV] = data.terminal_upper[kV] = 0.0;
  }
  double speed_bound(const TerminalChoice&, double, const LaneWidths&) const override { return 0.0; }

 private:
  double v_cap_;
};

}  // namespace

std::unique_ptr<TerminalSet> make_no_terminal(const TerminalSetup& setup) {
  return std::make_unique<NoTerminal>(setup);
}
std::unique_ptr<TerminalSet> make_zero_velocity_terminal(const TerminalSetup& setup) {
  return std::make_unique<ZeroVelocityTerminal>(setup);
}

}  // namespace advroad::mpc
