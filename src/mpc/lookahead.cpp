#include "mpc/lookahead.hpp"

#include <algorithm>

namespace advroad {

double road_lookahead_m(double top_speed, double horizon_s, double a_max, double stop_distance_factor) {
  const double v = std::max(top_speed, kLookaheadMinSpeed);
  const double stop = 1.5 * v * v / a_max;
  return v * horizon_s + stop_distance_factor * stop + kLookaheadMarginM;
}

}  // namespace advroad
