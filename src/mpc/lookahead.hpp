#pragma once
// How much road ahead of the car must be known when the road arrives piecewise (the
// SUMO plugin reads the ego's route lane by lane): the part the controller looks at.
namespace advroad {

// The controller looks at the road up to its horizon's end and, for adaptive kmax,
// `stop_distance_factor` stopping distances beyond it (Algorithm 1, see
// mpc/adaptive_kmax.hpp, whose stopping distance 0.5 a t^2 + v t with t = v / a is
// 1.5 v^2 / a). At the top speed v the car can drive, over the horizon T:
//
//   reach = v T + stop_distance_factor * 1.5 v^2 / a_max + kLookaheadMarginM,
//   v = max(top_speed, kLookaheadMinSpeed)
//
// - v T bounds the horizon's end as long as the car keeps below top_speed (the
//   fastest speed limit read so far, or the car's speed when that is higher).
// - The minimum speed lets a car that starts from rest read more than its own length.
// - The margin covers the road's fit, which is not final near the last points read,
//   and the longer window of a controller that plans with less than a_max
//   (planning_accel_fraction f makes its stopping distance 1/f times longer): with
//   a_max = a_comb_max and f = 0.9, up to stopping distances of 300 m (about 18 m/s
//   with a_comb_max = 1.6 m/s^2). Faster, Algorithm 1's window can end past the
//   known road, by up to stop_distance_factor * stop * (1/f - 1) - margin right
//   before the feed reads more (plugin/road_feed.hpp reads 200 m beyond the reach).
constexpr double kLookaheadMinSpeed = 5.0;   // [m/s]
constexpr double kLookaheadMarginM = 50.0;   // [m]

double road_lookahead_m(double top_speed, double horizon_s, double a_max, double stop_distance_factor);

}  // namespace advroad
