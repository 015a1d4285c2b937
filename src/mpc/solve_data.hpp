#pragma once
// What changes from one solve of the path-following NLP to the next.
#include <vector>

#include "mpc/ocp.hpp"

namespace advroad::mpc {

// Speed limits and lane widths are piecewise constant in s (not differentiable), so
// they are evaluated at the warm start's predicted s_k and held fixed during the solve.
struct SolveData {
  PathState<double> x0{0, 0, 0, 0};
  Input<double> u_prev{0, 0};
  std::vector<double> speed_limit;  // per node
  std::vector<LaneWidths> lanes;    // per node
  TerminalMode terminal_mode = TerminalMode::none;
  double kmax = 0.0;    // Z_DD or network parameter
  double v_bar = 35.0;  // Z_DD speed cap
  double nn_cutoff = 0.25;
  // Radius of U(v) and a_max of Z_DD's speed rows in this solve [m/s^2]; 0: the car's
  // a_comb_max. The controller plans with a margin below the car's limit and uses the
  // full limit only to recover (see MpcConfig::planning_accel_fraction).
  double accel_limit = 0.0;
  const RoadView* road = nullptr;
};

}  // namespace advroad::mpc
