#pragma once
// What changes from one solve of the path-following NLP to the next.
#include <array>
#include <limits>
#include <vector>

#include "mpc/ocp.hpp"
#include "mpc/path_limit.hpp"

namespace advroad::mpc {

// A cap on the braking of the inputs u_k from node from_node on: a_k >= -cap. A box
// bound, not a row (dd-envelope's mpc.envelope.inner_brake_from_s; from N + 1: off).
struct BrakeCap {
  int from_node = std::numeric_limits<int>::max();
  double cap = 0.0;  // [m/s^2]

  // Whether it bounds any input of a horizon of N + 1 inputs.
  bool active(int horizon_steps) const { return from_node <= horizon_steps; }
  // The largest braking it allows at input k.
  double max_brake(int k) const { return k >= from_node ? cap : std::numeric_limits<double>::infinity(); }
};

class BrakingEnvelope;

// Speed limits and lane widths are piecewise constant in s (not differentiable), so
// they are evaluated at the warm start's predicted s_k and held fixed during the solve.
struct SolveData {
  PathState<double> x0{0, 0, 0, 0};
  Input<double> u_prev{0, 0};
  std::vector<double> speed_limit;  // per node
  std::vector<LaneWidths> lanes;    // per node
  // The terminal set of this solve (written by TerminalSet::apply): the curvature of
  // Z_DD's speed rows (0: the rows are the trivial -a_max <= 0), whether the network's
  // row h_nn(x_{N+1}; network_kmax) >= nn_cutoff is on (off: the row is 0 in [-1, 1]),
  // and bounds on (s, d, mu, v)_{N+1}, intersected with the node's own.
  double zdd_kmax = 0.0;
  bool network_on = false;
  double network_kmax = 0.0;
  double nn_cutoff = 0.25;
  // dd-envelope's V(s) (braking_envelope.hpp; null: its row is inactive).
  const BrakingEnvelope* envelope = nullptr;
  // dd-envelope's stop line at the inner nodes (envelope_stop_piece.hpp): where the car
  // must have stopped and the braking b it is measured with (0: the rows are off).
  double stop_line_s = 0.0;
  double stop_line_brake = 0.0;
  // dd-envelope's penalty on every node's progress in its rest set
  // (rest_progress_piece.hpp; 0: off).
  double rest_progress_penalty = 0.0;
  // dd-envelope's cap on braking at the inner inputs (TerminalSet::brake_cap).
  BrakeCap brake_cap;
  std::array<double, 4> terminal_lower{-2e19, -2e19, -2e19, -2e19};
  std::array<double, 4> terminal_upper{2e19, 2e19, 2e19, 2e19};
  // Radius of U(v) and a_max of Z_DD's speed rows in this solve [m/s^2]; 0: the car's
  // a_comb_max. The controller plans with a margin below the car's limit and uses the
  // full limit only to recover (see MpcConfig::planning_accel_fraction).
  double accel_limit = 0.0;
  const RoadView* road = nullptr;
  // The traffic's limit on s along the horizon (path_limit_piece.hpp; inactive: none).
  PathLimit path_limit;

  // No terminal constraint (before TerminalSet::apply).
  void clear_terminal() {
    zdd_kmax = 0.0;
    network_on = false;
    network_kmax = 0.0;
    envelope = nullptr;
    stop_line_s = stop_line_brake = 0.0;
    rest_progress_penalty = 0.0;
    brake_cap = BrakeCap{};
    terminal_lower.fill(-2e19);
    terminal_upper.fill(2e19);
  }
};

}  // namespace advroad::mpc
