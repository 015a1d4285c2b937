#pragma once
// Analytical discriminating domain Z_DD (SPEC section 4, Theorem 1 and the
// steering-rate proposition).
#include <cmath>

#include "model/curvilinear.hpp"
#include "model/road_constraint.hpp"
#include "model/vehicle.hpp"

namespace advroad {

// Z_DD's band of offsets: at mu = 0 the car lies within the lane for d in
// [-(w_r - W_c / 2), w_l - W_c / 2]. Empty (lower > upper) when the car does not fit.
// The one formula for the terminal sets' d bounds and the backup manoeuvre's offset.
struct OffsetBand {
  double lower = 0.0;
  double upper = 0.0;
  bool empty() const { return lower > upper; }
};
inline OffsetBand dd_offset_band(const VehicleParams& car, const LaneWidths& lane) {
  return {-(lane.right - car.half_width()), lane.left - car.half_width()};
}

// The largest |d| the road constraint allows at mu = 0.
double dd_max_offset(const VehicleParams& car, const LaneWidths& lane);

// Largest kmax for which the steady-state policy respects the steering limit
// everywhere in Z_DD: tan(delta_max) / (L + d_max tan(delta_max)). (The paper
// prints the inequality the other way round; its proof needs kmax <= bound.)
double dd_kmax_bound(const VehicleParams& car, const LaneWidths& lane);

// Velocity bound of Z_DD at offset d: min(v_bar, sqrt(a_max (1 - |d kmax|) / kmax));
// kmax = 0 gives v_bar.
double dd_speed_bound(double d, double kmax, double v_bar, const VehicleParams& car);

// The steady-state policy of the proof: delta = atan(kappa L / (1 - d kappa)), a = 0.
Input<double> steady_state_policy(double d, double kappa, const VehicleParams& car);

// Largest curvature change per step that keeps the steady-state policy within a
// steering-rate limit d_delta per step, so Z_DD stays a discriminating domain.
// The paper states tan(d_delta) (1 - d_max kmax) / L, but its proof keeps the
// denominator 1 - d kappa fixed while kappa changes; the policy's slope is
// L / (1 - d kappa)^2, so the bound that holds is d_delta (1 - d_max kmax)^2 / L
// (atan is 1-Lipschitz). This returns the one that holds.
double dd_curvature_rate_bound(double d_delta, double kmax, const VehicleParams& car, const LaneWidths& lane);
// The bound as the paper prints it (slightly too large, kept for comparison).
double dd_curvature_rate_bound_as_printed(double d_delta, double kmax, const VehicleParams& car, const LaneWidths& lane);

// Z_DD with its parameters bound, for membership tests.
struct DiscriminatingDomain {
  VehicleParams car;
  LaneWidths lane;
  double kmax = 0.0;
  double v_bar = 35.0;

  double d_min() const { return dd_offset_band(car, lane).lower; }
  double d_max() const { return dd_offset_band(car, lane).upper; }
  double speed_bound(double d) const { return dd_speed_bound(d, kmax, v_bar, car); }
  // tol widens every bound, for states that come out of a numerical solver.
  bool contains(const ReducedState<double>& z, double tol = 0.0) const;
};

// Throws InputError unless kmax is in (0, dd_kmax_bound] and the lane fits the car.
void check_dd_parameters(double kmax, const VehicleParams& car, const LaneWidths& lane);

}  // namespace advroad
