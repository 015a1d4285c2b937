#pragma once
// What the traffic the ego sees (traffic_view.hpp) asks of its plan (SPEC 8.2): the
// path limit at every node (mpc/path_limit.hpp: behind the worst-case leader, before
// a stop line) and the points the braking envelope must stop before (dd-envelope's
// obstacles), both for the car's reference point, the rear axle.
#include <vector>

#include "model/vehicle.hpp"
#include "mpc/path_limit.hpp"
#include "scenario.hpp"
#include "traffic_view.hpp"

namespace advroad {

struct TrafficLimits {
  mpc::PathLimit limit;
  std::vector<double> obstacles_s;
  bool stop_for_signal = false;  // the signal ahead is a stop (red, or a yellow the ego can stop for)
  bool stop_for_minor_link = false;
};

// [m] the ego's front bumper stops this far before a stop line.
inline constexpr double kStopLineMarginM = 1.0;

// The leader's worst-case braking b_L under the scenario's traffic.leader_decel.
double leader_worst_decel(const LeaderView& leader, const Scenario::Traffic& traffic);

// `rear_s`, `speed`: the ego's reference point on the path and its speed.
// `yield`: the stop line of seen.minor is a stop (yield_rule.hpp decides).
TrafficLimits traffic_limits(const TrafficSnapshot& seen, const Scenario::Traffic& traffic, const VehicleParams& car,
                             double rear_s, double speed, bool yield = false);

// The distance the car needs to stop from `speed` at the braking a stop line is held
// for (part of its a_max: the plan keeps some of U(v) for the lateral acceleration).
double line_stopping_distance(const VehicleParams& car, double speed);

// Rear axle to front bumper.
inline double front_overhang(const VehicleParams& car) { return car.rear_to_centre + car.half_length(); }

}  // namespace advroad
