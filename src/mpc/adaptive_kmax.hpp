#pragma once
// Adaptive worst-case curvature (SPEC section 5, the paper's Algorithm 1).
#include "mpc/mpc_config.hpp"
#include "road/road_view.hpp"

namespace advroad {

// Arc-length interval [begin, end] of the road that Algorithm 1 looks at.
struct LookaheadWindow {
  double begin = 0.0;
  double end = 0.0;
};

// From the previous solution's terminal progress s_T and speed v_T:
// t_stop = v_T / a_max, s_stop = 0.5 a_max t_stop^2 + v_T t_stop,
// window = [s_T, s_T + factor * s_stop].
LookaheadWindow kmax_lookahead(double s_terminal, double v_terminal, double a_max, double factor);

// Without a previous solution: a window that contains the look-ahead window of every
// terminal state reachable from (s0, v0) within the horizon (v_T <= v0 + a_max T,
// s_T <= s0 + v_T,max T), so the first kmax is not smaller than Algorithm 1's.
LookaheadWindow kmax_lookahead_cold(double s0, double v0, double horizon_s, double a_max, double v_cap,
                                    double factor);

// Smallest speed limit over the window, sampled every `step` metres and at both ends
// (limits are piecewise constant; a zone shorter than `step` may be missed).
double min_speed_limit(const RoadView& road, const LookaheadWindow& window, double step);

// The smallest half-widths on each side over the window, sampled every `step` metres
// and at its end: the lane the backup manoeuvre after the horizon keeps to.
LaneWidths narrowest_lane(const RoadView& road, const LookaheadWindow& window, double step);

// kmax_t from the true maximum ahead; see KmaxSmoothing for the two rules. update()
// returns the value for the NLP: the smoothed one, held while it decays by less than
// decay_quantum (never below the smoothed value, so no less conservative).
class KmaxFilter {
 public:
  explicit KmaxFilter(const AdaptiveKmaxConfig& config) : config_(config) {}
  double update(double kmax_ahead);
  double smoothed() const { return smoothed_; }
  void reset() { has_previous_ = false; }

 private:
  AdaptiveKmaxConfig config_;
  bool has_previous_ = false;
  double smoothed_ = 0.0;
  double held_ = 0.0;
};

}  // namespace advroad
