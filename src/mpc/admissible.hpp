#pragma once
// Admissible inputs (SPEC section 2): the controller never emits an input outside its
// box limits or the combined-acceleration set U(v). The fail-safe policy is the backup
// manoeuvre of mpc/backup_tracker.hpp.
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

}  // namespace advroad
