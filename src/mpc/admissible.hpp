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

// The fail-safe policy of the Z_DD proof: steady-state steering
// delta = atan(kappa L / (1 - d kappa)) for the curvature at x.s (clipped to its limits),
// braking with the acceleration budget U(v) leaves; no braking below standstill within
// one step of length ts.
Input<double> failsafe_input(const PathState<double>& x, const RoadView& road, const VehicleParams& car, double ts);

}  // namespace advroad
