#pragma once
// The ego at a minor link (SPEC 8.2; SUMO's link states m, s, w): the stop line is a
// stop until the foes' approaches are clear, i.e. no foe reaches the junction
// (traffic_view.hpp's foe_arrival_s) before traffic.yield_gap_s after the soonest
// the ego can reach its line (the gap is the ego's time to cross; a foe that comes
// earlier passes before it, and is waited for too). At a yield link (m) a
// clear junction is crossed without stopping; at a stop sign (s) or an all-way stop
// (w) the ego first comes to rest at the line, then goes when clear. A line the ego
// can no longer stop before (at the braking traffic_rules.hpp holds lines for) is
// no stop: it is committed, and clears the junction.
#include <string>

#include "model/vehicle.hpp"
#include "scenario.hpp"
#include "traffic_view.hpp"

namespace advroad {

class YieldRule {
 public:
  // [m/s] below this, within kAtLineM of the line, the ego has stopped at a stop sign.
  static constexpr double kStoppedSpeed = 0.2;
  static constexpr double kAtLineM = 3.0;

  explicit YieldRule(const Scenario::Traffic& traffic) : gap_s_(traffic.yield_gap_s) {}

  // The soonest the front bumper covers `distance` from `speed`: at the car's a_max,
  // up to `speed_limit`.
  static double ego_arrival_s(double distance, double speed, double accel, double speed_limit);

  // Whether seen.minor's stop line is a stop for the plan now (the `yield` argument
  // of traffic_limits); remembers the stop at a stop sign.
  bool must_stop(const TrafficSnapshot& seen, const VehicleParams& car, double rear_s, double speed);

  // No foe comes before the ego (arriving at `ego_arrival_s`) has crossed.
  bool clear(const MinorLinkView& link, double ego_arrival_s) const {
    return link.foe_arrival_s > ego_arrival_s + gap_s_;
  }

 private:
  double gap_s_;
  std::string stopped_at_;  // the approach lane where the ego came to rest at a stop sign
};

}  // namespace advroad
