#include "mpc/braking_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace advroad::mpc {
namespace {

// [m] an obstacle this far behind s_begin still counts: the car that stopped at it
// (up to round-off or the plant's mismatch) has not passed it.
constexpr double kObstacleReachedM = 1.0;
// The smooth envelope on [s_j, s_{j+1}] takes its slope from the grid's intervals up
// to this many spacings ahead (see compute's control points).
constexpr int kSlopeReach = 3;

// The speed cap of one interval: the limit, v_bar and the lateral-acceleration limit
// of the steady-state policy at |d| <= d_max, v^2 k / (1 - d_max k) <= a_max.
double interval_cap(double k, double limit, const EnvelopeInput& in) {
  double cap = std::min(limit, in.v_bar);
  if (k > 0.0) cap = std::min(cap, std::sqrt(in.a_max * std::max(0.0, 1.0 - in.d_max * k) / k));
  return std::max(0.0, cap);
}

// c = k / (1 - d_max k): a_lat = c v^2.
double lateral_factor(double k, double d_max) {
  const double room = 1.0 - d_max * k;
  return room > 0.0 ? k / room : std::numeric_limits<double>::infinity();
}

// The largest V_i^2 = x with x = x1 + 2 h b(x + m), b(y) = sqrt(a^2 - (c y)^2) - r: the
// braking U(v) leaves less the reserve r = (1 - f) a, evaluated at a speed^2 m above
// V_i^2 (m = 0: at the larger speed V_i itself, conservative, SPEC 8.1). With
// y = x + m and y1 = x1 + m - 2 h r the left side grows and the right falls with y:
// one root, from (1 + 4 h^2 c^2) y^2 - 2 y1 y + y1^2 - 4 h^2 a^2 = 0. Without a real
// root, or below x1, no braking is left: x = x1 (the cap decides).
double backward_speed_sq(double x1, double m, double h, double a, double c, double f) {
  const double reserve = (1.0 - f) * a;
  const double y1 = x1 + m - 2.0 * h * reserve;
  const double q = 4.0 * h * h * c * c;
  const double disc = (1.0 + q) * 4.0 * h * h * a * a - q * y1 * y1;
  if (!(disc >= 0.0)) return x1;
  return std::max(x1, (y1 + std::sqrt(disc)) / (1.0 + q) - m);
}

}  // namespace

double envelope_backup_brake(double a_lat, double a_max, double brake_fraction) {
  const double rest = std::sqrt(std::max(0.0, a_max * a_max - a_lat * a_lat));
  return std::max(0.0, rest - (1.0 - brake_fraction) * a_max);
}

BrakingEnvelope BrakingEnvelope::compute(const EnvelopeInput& in) {
  BrakingEnvelope env;
  const RoadView& road = *in.road;
  const double h = in.spacing;
  env.h_ = h;
  // The grid's end: the last grid point at or before s_known and before the first
  // obstacle ahead, where V takes the value beyond (an obstacle: 0).
  double s_end = in.s_known;
  bool stop_at_end = in.beyond == BeyondKnown::stop;
  for (double obstacle : in.obstacles_s)
    if (obstacle >= in.s_begin - kObstacleReachedM && obstacle <= s_end) s_end = obstacle, stop_at_end = true;
  if (stop_at_end) env.stop_by_ = s_end;
  env.first_ = static_cast<long>(std::floor(in.s_begin / h));
  const long last = std::max(env.first_ + 1, static_cast<long>(std::floor(s_end / h)));
  const int n = static_cast<int>(last - env.first_) + 1;
  env.values_.assign(n, 0.0);
  env.brake_.assign(n, 0.0);
  if (!stop_at_end) {
    // adversarial road beyond s_known: its speed (open: none), held over the known rest
    // [s_last, s_known] within that rest's caps.
    const double k = in.kmax_unknown;
    double v = in.beyond == BeyondKnown::adversarial_road ? std::sqrt(in.a_max * std::max(0.0, 1.0 - in.d_max * k) / k)
                                                          : std::numeric_limits<double>::infinity();
    const double rest_k = road.max_abs_curvature(last * h, s_end);
    v = std::min(v, interval_cap(rest_k, road.speed_limit(last * h), in));
    env.values_[n - 1] = v;
  }
  // The braking of interval i must also be what the backup has wherever the smooth
  // envelope takes its slope from this interval (see smooth_sq): over
  // [s_{i-3}, s_{i+1}], at speeds up to max(V_{i-2}, V_{i-1}, V_i), which the pass
  // does not know yet but bounds: V_{i-2}^2 <= V_i^2 + 4 h f a_max. (Without this the
  // smooth envelope falls faster than the backup can brake where b grows along s: on
  // a bend's exit at its lateral limit while braking for a tighter bend, measured on
  // the country road with the model as the plant, 5 infeasible candidates.)
  const double follow_margin_sq = 2.0 * (kSlopeReach - 1) * h * in.brake_fraction * in.a_max;
  // max |kappa| over each grid interval [s_j, s_{j+1}], j = -kSlopeReach .. n - 2 (at
  // j + kSlopeReach), queried once: interval i's cap takes its own, its braking the
  // largest over [s_{i-kSlopeReach}, s_{i+1}].
  std::vector<double> interval_k(n - 1 + kSlopeReach);
  for (int j = -kSlopeReach; j <= n - 2; ++j)
    interval_k[j + kSlopeReach] = road.max_abs_curvature(env.grid_s(j), env.grid_s(j + 1));
  for (int i = n - 2; i >= 0; --i) {
    const double s0 = env.grid_s(i), s1 = env.grid_s(i + 1);
    const double k = interval_k[i + kSlopeReach];
    // The limit is piecewise constant: the lower of the two ends (a step inside an
    // interval of <= 1 m is met at the next grid point).
    const double limit = std::min(road.speed_limit(s0), road.speed_limit(s1));
    const double cap = interval_cap(k, limit, in);
    const auto reach = interval_k.begin() + i;  // intervals i - kSlopeReach .. i
    const double c = lateral_factor(*std::max_element(reach, reach + kSlopeReach + 1), in.d_max);
    const double x1 = env.values_[i + 1] * env.values_[i + 1];
    const double v =
        std::min(cap, std::sqrt(backward_speed_sq(x1, follow_margin_sq, s1 - s0, in.a_max, c, in.brake_fraction)));
    env.values_[i] = v;
    const double a_lat = std::min(in.a_max, lateral_factor(k, in.d_max) * v * v);
    env.brake_[i] = envelope_backup_brake(a_lat, in.a_max, in.brake_fraction);
  }
  // Control point m of the padded grid (ghost points hold the end values) is used by
  // the spline's intervals m-3..m, whose grid points are m-3..m+1: its value is the
  // minimum of V^2 there, so every interval's four control points lie below both of
  // its grid values.
  const int padded = n + 2 * kPad;
  auto padded_value = [&](int p) {
    const double v = env.values_[std::clamp(p - kPad, 0, n - 1)];
    return v * v;
  };
  env.control_.assign(padded + 2, 0.0);
  for (int m = 0; m < padded + 2; ++m) {
    double lowest = std::numeric_limits<double>::infinity();
    for (int p = std::max(0, m - 3); p <= std::min(padded - 1, m + 1); ++p) lowest = std::min(lowest, padded_value(p));
    env.control_[m] = lowest;
  }
  // The spline's interval q blends control points q..q+3: it is 0 from the first
  // interval whose control points and all later ones are 0.
  int zero_from = static_cast<int>(env.control_.size());
  while (zero_from > 0 && env.control_[zero_from - 1] <= 0.0) --zero_from;
  if (zero_from < static_cast<int>(env.control_.size()))
    env.rest_from_ = (env.first_ - kPad + zero_from) * h;
  return env;
}

double BrakingEnvelope::grid_at(double s) const {
  if (values_.empty()) return 0.0;
  const double u = s / h_ - first_;
  if (u <= 0.0) return values_.front();
  const int i = static_cast<int>(u);
  if (i >= grid_points() - 1) return values_.back();
  const double t = u - i;
  return (1.0 - t) * values_[i] + t * values_[i + 1];
}

double BrakingEnvelope::stop_position(double s, double v) const {
  if (values_.empty()) return s;
  int i = std::clamp(static_cast<int>(std::floor(s / h_ - first_)), 0, grid_points() - 1);
  double x = v * v, at = s;
  while (x > 0.0 && i < grid_points() - 1) {
    const double next = grid_s(i + 1);
    const double ds = next - at;
    const double b = brake_[i];
    if (x <= 2.0 * b * ds) return at + x / (2.0 * b);
    x -= 2.0 * b * ds;
    at = next;
    ++i;
  }
  return at;
}

}  // namespace advroad::mpc
