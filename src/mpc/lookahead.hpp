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
// - The margin covers the road's fit, which is not final within refit_length (15 m)
//   of the last points read (the braking envelope counts that stretch as not yet
//   known, SPEC 8.1), and the distance driven between two reads.
// a_max is the controller's planning a_max (a_comb_max * planning_accel_fraction):
// Algorithm 1's window and the braking envelope's stopping distance v^2 / (2 a_max)
// are both measured with it, so the known road then always reaches past the
// horizon's end plus stop_distance_factor stopping distances plus the margin, and the
// settled road (length less refit_length) past the horizon's reach plus the stopping
// distance at the top speed.
constexpr double kLookaheadMinSpeed = 5.0;   // [m/s]
constexpr double kLookaheadMarginM = 50.0;   // [m]

double road_lookahead_m(double top_speed, double horizon_s, double a_max, double stop_distance_factor);

}  // namespace advroad
