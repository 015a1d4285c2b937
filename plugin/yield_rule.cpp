#include "yield_rule.hpp"

#include "traffic_rules.hpp"

#include <algorithm>
#include <cmath>

namespace advroad {

double YieldRule::ego_arrival_s(double distance, double speed, double accel, double speed_limit) {
  if (distance <= 0) return 0.0;
  const double v = std::max(0.0, speed), cap = std::max(v, speed_limit);
  // Accelerating to the cap takes (cap - v) / a over (cap^2 - v^2) / (2 a).
  const double ramp = (cap * cap - v * v) / (2.0 * accel);
  if (distance <= ramp || !std::isfinite(cap)) return (std::sqrt(v * v + 2.0 * accel * distance) - v) / accel;
  return (cap - v) / accel + (distance - ramp) / cap;
}

bool YieldRule::must_stop(const TrafficSnapshot& seen, const VehicleParams& car, double rear_s, double speed) {
  if (!seen.minor) return false;
  const MinorLinkView& link = *seen.minor;
  const double front = rear_s + front_overhang(car);
  const bool can_stop = front + line_stopping_distance(car, speed) <= link.stop_line_s;
  if (link.stop_first() && stopped_at_ != link.from_lane) {
    if (speed >= kStoppedSpeed || link.stop_line_s - front > kAtLineM) return can_stop;
    stopped_at_ = link.from_lane;
  }
  const double arrival = ego_arrival_s(link.stop_line_s - front, speed, car.a_comb_max, link.speed_limit);
  return !clear(link, arrival) && can_stop;
}

}  // namespace advroad
