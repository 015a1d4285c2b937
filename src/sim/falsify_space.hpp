#pragma once
// The falsifier's search spaces: a point x in the unit cube [0, 1]^n decoded into a
// case (sim/falsify_case.hpp). Every space has the same four leading coordinates:
//
//   x[0] speed limit    speed_limit_min + x (speed_limit_max - speed_limit_min)
//   x[1] start speed    x * speed limit
//   x[2] start offset   d0 = -l_r sin mu0 + (2x - 1) start_d_fraction (w - C_w(mu0)):
//                       the car centred on the lane at heading mu0, moved across it by
//                       up to start_d_fraction of its free room (not up to the edge, so
//                       that the margin is not smallest at the start by construction)
//   x[3] start heading  mu0 = (2x - 1) start_mu_max
//
// then per knot k (knots of them), after a straight run-up:
//
// - road: (kappa_k, hold_k): the curvature goes to kappa_k = (2x - 1) kappa_max over
//   a clothoid (at the steering-rate proposition's curvature-rate bound, or over
//   1 m without it) and holds for hold_k in [hold_min_m, hold_max_m]. The road is
//   known whole from the start, as in the stress test.
// - reactive: (|kappa_k|, hold_k, w_k): the road is revealed as the car's look-ahead
//   reaches its end, one knot at a time, so each knot starts where the look-ahead
//   ends at the moment it is revealed. Its magnitude |kappa_k| = x kappa_max and hold
//   are decision variables; its sign is chosen then, against the car's state:
//   sign(kappa_k) = -sign((1 - w_k) d / d_room + w_k mu / start_mu_ref), i.e. a bend
//   that carries a car which sits (w_k = 0) or heads (w_k = 1) to one side further to
//   that side.
// - leader: the road space's knots, and a car ahead (sim/scripted_leader.hpp) whose
//   script is searched: (gap, speed), then per braking (t, decel, duration). Its
//   cruise speed is x times the speed limit; its start gap g_0 + the ego's stopping
//   distance from its start speed at a_max + x leader_gap_max_m (else most starts
//   would lie outside the feasible set); braking k starts at x braking_window_s,
//   decelerates at (0.05 + 0.95 x) b_L (b_L: leader_decel) for 0.3 + 8 x seconds.
//   The objective is the smaller of the road margin and the gap (falsify_objective).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/vehicle.hpp"
#include "sim/falsify_case.hpp"

namespace advroad {

enum class FalsifySpace { road, reactive, leader };
std::string space_name(FalsifySpace space);
FalsifySpace parse_space(const std::string& name);  // InputError naming the value

struct FalsifySpaceSpec {
  FalsifySpace space = FalsifySpace::road;
  int knots = 10;                  // 10 .. 30
  double kappa_max = 0.05;         // [1/m]
  bool rate_bound = true;          // clothoids at the curvature-rate bound (else 1 m)
  double steering_rate = 0.02;     // [rad/step] of the proposition
  double ts = 0.05;                // control step [s]
  double hold_min_m = 5.0, hold_max_m = 40.0;
  double run_up_m = 30.0;
  double half_width = 1.5;
  double speed_limit_min = 5.0, speed_limit_max = 22.2;
  double start_d_fraction = 0.5;
  double start_mu_max = 0.05;      // [rad]
  // leader
  int brakings = 4;                // 1 .. 20
  double leader_decel = 9.0;       // b_L [m/s^2]
  double standstill_gap_m = 3.0;   // g_0
  double leader_gap_max_m = 40.0;
  double braking_window_s = 40.0;
};

// InputError naming the option (given as the CLI's flag names) when out of range.
void validate(const FalsifySpaceSpec& spec, const VehicleParams& car);

int space_dimension(const FalsifySpaceSpec& spec);

// The case of point x, with the start state, speed limit and segments[0] (the
// run-up) filled in; `base` gives the rest (variant, horizon, files, time limit).
FalsifyCase decode_case(const FalsifySpaceSpec& spec, const VehicleParams& car, const std::vector<double>& x,
                        const FalsifyCase& base);
// The source of the knots after the run-up: fixed ones (road) or chosen against the
// car when revealed (reactive).
std::unique_ptr<SegmentSource> decode_source(const FalsifySpaceSpec& spec, const VehicleParams& car,
                                             const std::vector<double>& x);

}  // namespace advroad
