#pragma once
// Admissible inputs and the fail-safe policy (SPEC sections 2 and 4): the controller
// never emits an input outside its box limits or the combined-acceleration set U(v).
#include "model/curvilinear.hpp"
#include "model/vehicle.hpp"
#include "road/road_view.hpp"

namespace advroad {

// delta in [-delta_max, delta_max], a in [accel_min, accel_max] and
// (v^2 tan(delta)/L)^2 + a^2 <= a_max^2 (+ tol).
bool is_admissible(const Input<double>& u, double v, const VehicleParams& car, double tol = 0.0);

// Projects u into the admissible set at speed v. Steering has priority (it keeps the
// car on the road): delta is clipped to its range and to the lateral budget, then a
// gets what is left of the combined budget. Non-finite components become 0.
Input<double> project_to_admissible(const Input<double>& u, double v, const VehicleParams& car);

// The fail-safe policy: the Z_DD proof's steady-state steering
// delta = atan(kappa L / (1 - d kappa)) for the curvature at x.s, plus a feedback
// -mu - atan(d / max(v, 1 m/s)) that steers back to the centre line (the proof's
// policy only holds d and mu, which drift on a real plant: measured, 0.44 -> 0.74 m in
// 2.5 s of fail-safe steps in a bend), clipped to the limits; braking with the
// acceleration budget U(v) leaves; no braking below standstill within one step of
// length ts. Linearised about the centre line (rear axle, wheelbase L, small angles):
// d' = v mu, mu' = -(v/L) (mu + d/v), so d'' + (v/L) d' + (v/L) d = 0: natural
// frequency sqrt(v/L), damping sqrt(v/L)/2 (0.96 at 10 m/s with L = 2.7 m).
Input<double> failsafe_input(const PathState<double>& x, const RoadView& road, const VehicleParams& car, double ts);

}  // namespace advroad
