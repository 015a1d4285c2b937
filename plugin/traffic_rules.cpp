#include "traffic_rules.hpp"

#include <algorithm>

namespace advroad {
namespace {

// [m/s^2] SUMO may report a deceleration of 0 (a parked vehicle's type, say): the
// worst case is then a leader that stops very hard.
constexpr double kMinLeaderDecel = 0.1;
// A red light is a stop while the car can stop before its line at this fraction of
// its a_max (the plan keeps some of U(v) for the lateral acceleration).
constexpr double kLightStopDecelFraction = 0.8;

// Where the front bumper (at `front`, needing `stopping` to stop) stops for a line:
// kStopLineMarginM before it, or at the line when it is already past that point (it
// crept up, or the light changed late).
double front_stop_point(double line_s, double front, double stopping) {
  const double line = line_s - kStopLineMarginM;
  return front + stopping > line ? line_s : line;
}

}  // namespace

double line_stopping_distance(const VehicleParams& car, double speed) {
  return speed * speed / (2.0 * kLightStopDecelFraction * car.a_comb_max);
}

double leader_worst_decel(const LeaderView& leader, const Scenario::Traffic& traffic) {
  using LeaderDecel = Scenario::Traffic::LeaderDecel;
  double b = traffic.leader_decel_mps2;
  if (traffic.leader_decel == LeaderDecel::emergency) b = std::max(leader.emergency_decel, leader.decel);
  if (traffic.leader_decel == LeaderDecel::decel) b = leader.decel;
  return std::max(b, kMinLeaderDecel);
}

TrafficLimits traffic_limits(const TrafficSnapshot& seen, const Scenario::Traffic& traffic, const VehicleParams& car,
                             double rear_s, double speed, bool yield) {
  TrafficLimits out;
  const double overhang = front_overhang(car);
  if (seen.leader) {
    // s_k + l_front + g_0 <= s_L(t_k), and the leader's worst-case stopping point
    // (less l_front + g_0) as an obstacle of the envelope.
    out.limit.leader_s = seen.leader->rear_s - overhang - traffic.standstill_gap_m;
    out.limit.leader_v = std::max(0.0, seen.leader->speed);
    out.limit.leader_b = leader_worst_decel(*seen.leader, traffic);
    out.obstacles_s.push_back(out.limit.leader_stop_s());
  }
  const double front = rear_s + overhang;
  const double stopping = line_stopping_distance(car, speed);
  if (seen.signal) {
    const double line = front_stop_point(seen.signal->stop_line_s, front, stopping);
    // Red: a stop while the car can still stop before the line (else it is already in
    // the junction, and must clear it). Yellow: a stop while it can stop at the
    // comfortable rate.
    const bool can_stop = front + stopping <= line;
    const bool comfortable = line - front >= speed * speed / (2.0 * traffic.comfort_decel);
    out.stop_for_signal = can_stop && (seen.signal->red() || (seen.signal->yellow() && comfortable));
    if (out.stop_for_signal) {
      out.limit.stop_s = line - overhang;
      out.obstacles_s.push_back(out.limit.stop_s);
    }
  }
  if (yield && seen.minor) {
    out.stop_for_minor_link = true;
    const double stop = front_stop_point(seen.minor->stop_line_s, front, stopping) - overhang;
    out.limit.stop_s = std::min(out.limit.stop_s, stop);
    out.obstacles_s.push_back(stop);
  }
  std::sort(out.obstacles_s.begin(), out.obstacles_s.end());
  return out;
}

}  // namespace advroad
