#pragma once
// Random adversarial roads for the stress test of the safety guarantee: the
// curvature is a random sequence of holds and clothoid transitions, bounded by
// kmax and, per control step, by the steering-rate proposition's curvature-rate
// bound (SPEC section 4), so every road is one the adversary of the game may play.
// The pieces meet these bounds; the Road fitted through their sampled centreline (a
// C2 curvature spline) rounds the kinks where a clothoid meets an arc and there
// overshoots them slightly: over 2,000 roads of 70 m (kappa_max 0.05), |kappa| up to
// 1.035 kappa_max and dkappa/ds up to 1.16 times the bound. The controllers (and the
// plant's projection) see the fitted road, with its true maximum, so the test is, if
// anything, harder than the game.
#include <cstdint>
#include <vector>

#include "model/vehicle.hpp"
#include "road/road.hpp"

namespace advroad {

struct RandomRoadSpec {
  double kappa_max = 0.05;        // |kappa| <= kappa_max [1/m]
  double length_m = 400.0;
  double half_width = 1.5;        // lane half-width each side [m]
  double speed_limit = 13.89;     // [m/s]
  double steering_rate = 0.02;    // |delta_k - delta_{k+1}| per control step [rad]
  double ts = 0.05;               // control step [s]
  double hold_min_m = 5.0, hold_max_m = 60.0;  // lengths of constant-curvature stretches
  double straight_start_m = 30.0; // a straight run-up before the adversary plays
  bool rate_bound = true;         // curvature changes at the curvature-rate bound (else over 1 m)
};

// Largest dkappa/ds the proposition allows at speeds up to the road's top speed
// (the Z_DD speed bound at kappa_max, capped by the speed limit).
double random_road_curvature_slope(const RandomRoadSpec& spec, const VehicleParams& car);

// The pieces of road number `index` of the family seeded by `seed` (reproducible:
// the same seed and index give the same road on any machine).
std::vector<RoadPiece> random_road_pieces(const RandomRoadSpec& spec, const VehicleParams& car, std::uint64_t seed,
                                          int index);

Road random_road(const RandomRoadSpec& spec, const VehicleParams& car, std::uint64_t seed, int index);

}  // namespace advroad
