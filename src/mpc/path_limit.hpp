#pragma once
// How far along the path the car's reference point (the rear axle) may be at time t
// from now (SPEC 8.2): behind the worst-case leader, which brakes at b_L from now
// until it stops, s_L(t) = s_L + v_L t - b_L t^2 / 2 up to t = v_L / b_L, and before
// a fixed stop point (a red light's stop line). Offsets (the car's front overhang, the
// standstill gap) are already subtracted by whoever sets it.
#include <algorithm>
#include <cmath>
#include <limits>

namespace advroad::mpc {

struct PathLimit {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  double leader_s = kNone;  // the limit behind the leader now [m]
  double leader_v = 0.0;    // [m/s]
  double leader_b = 1.0;    // [m/s^2], > 0
  double stop_s = kNone;    // a fixed limit [m]

  bool active() const { return std::isfinite(leader_s) || std::isfinite(stop_s); }
  // Where the leader's worst case comes to rest.
  double leader_stop_s() const { return leader_s + leader_v * leader_v / (2.0 * leader_b); }
  // Once the worst case has stopped, exactly leader_stop_s(): the same number as the
  // envelope's obstacle, so that the NLP can tell a row at that value from a tighter one
  // (PathFollowingNlp::screen_path_limit_rows).
  double at(double t) const {
    if (!std::isfinite(leader_s)) return stop_s;
    const double t_stop = leader_v / leader_b;
    if (t >= t_stop) return std::min(stop_s, leader_stop_s());
    const double tt = std::max(t, 0.0);
    return std::min(stop_s, leader_s + leader_v * tt - 0.5 * leader_b * tt * tt);
  }
};

}  // namespace advroad::mpc
