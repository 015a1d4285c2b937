#include "mpc/adaptive_kmax.hpp"

#include <algorithm>
#include <cmath>

namespace advroad {

static double stopping_distance(double v, double a_max) {
  const double t_stop = std::max(0.0, v) / a_max;
  return 0.5 * a_max * t_stop * t_stop + std::max(0.0, v) * t_stop;
}

LookaheadWindow kmax_lookahead(double s_terminal, double v_terminal, double a_max, double factor) {
  return {s_terminal, s_terminal + factor * stopping_distance(v_terminal, a_max)};
}

LookaheadWindow kmax_lookahead_cold(double s0, double v0, double horizon_s, double a_max, double v_cap,
                                    double factor) {
  const double v_high = std::min(std::max(0.0, v0) + a_max * horizon_s, std::max(v_cap, v0));
  const double s_high = s0 + v_high * horizon_s;
  return {s0, s_high + factor * stopping_distance(v_high, a_max)};
}

double min_speed_limit(const RoadView& road, const LookaheadWindow& window, double step) {
  double lowest = std::min(road.speed_limit(window.begin), road.speed_limit(window.end));
  const double length = window.end - window.begin;
  const int samples = static_cast<int>(std::ceil(length / step));
  for (int i = 1; i < samples; ++i) lowest = std::min(lowest, road.speed_limit(window.begin + i * step));
  return lowest;
}

LaneWidths narrowest_lane(const RoadView& road, const LookaheadWindow& window, double step) {
  LaneWidths narrowest = road.widths(window.begin);
  for (double s = window.begin + step;; s += step) {
    const LaneWidths w = road.widths(std::min(s, window.end));
    narrowest.left = std::min(narrowest.left, w.left);
    narrowest.right = std::min(narrowest.right, w.right);
    if (s >= window.end) break;
  }
  return narrowest;
}

double KmaxFilter::update(double kmax_ahead) {
  if (!has_previous_) {
    has_previous_ = true;
    smoothed_ = held_ = kmax_ahead;
    return held_;
  }
  const double blended = (1.0 - config_.lambda) * smoothed_ + config_.lambda * kmax_ahead;
  smoothed_ = config_.smoothing == KmaxSmoothing::one_sided ? std::max(kmax_ahead, blended) : blended;
  if (smoothed_ >= held_ || smoothed_ < (1.0 - config_.decay_quantum) * held_) held_ = smoothed_;
  return held_;
}

}  // namespace advroad
