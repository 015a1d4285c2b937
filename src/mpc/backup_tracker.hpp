#pragma once
// The backup manoeuvre of the braking envelope (SPEC section 8.1) as a feedback law:
// what the controller applies at every step without an accepted solve (the fallback,
// for every terminal set) and the fail-safe policy. From the measured state it steers
// to hold a constant lateral offset d_b with mu -> 0 and brakes along the backup's
// braking profile.
//
// Steering (feedback linearisation of the kinematic model, SPEC 1, at the rear axle):
//
//   tan(delta) = kappa L cos(mu) / (1 - d kappa) - k_d(v) (d - d_b) - k_mu(v) sin(mu),
//   k_d(v) = L w^2 / v_f^2,   k_mu(v) = 2 zeta w L / v_f,   v_f = max(v, min_speed),
//
// the steady-state steering for the curvature at s (at mu = 0, d = d_b it is the
// Z_DD policy atan(kappa L / (1 - d kappa)) exactly) plus a proportional term on
// d - d_b and a derivative term on mu (d' = v sin(mu)). With it the model gives
// mu' = -(w^2 (d - d_b) + 2 zeta w d') / v, i.e. e = d - d_b follows
// e'' + 2 zeta w e' + w^2 e = 0 (up to cos(mu) and the speed change): a second-order
// response of natural frequency w and damping zeta at any speed above min_speed
// (below it the gains are held, the response only slower).
//
// Braking: the deceleration U(v) leaves to the backup at the current speed and
// curvature, b = f sqrt(a_plan^2 - a_lat^2) with a_lat = v^2 |kappa| / (1 - |d kappa|),
// a_plan the planning a_max and f = feasibility_brake_fraction; never below a
// standstill within one period. The envelope V(s) assumes the backup brakes with
// sqrt(a_plan^2 - a_lat^2) - (1 - f) a_plan (BrakingEnvelope), which is never more:
// with r = sqrt(a_plan^2 - a_lat^2) <= a_plan, f r - (r - (1 - f) a_plan)
// = (1 - f)(a_plan - r) >= 0, so this law brakes at least at the envelope's rate.
// Above the planning margin (a_lat > a_plan: the car is faster than the backup
// assumes, because the plan cut the bend or the plant drifted), that leaves nothing,
// and steering alone would hold the overspeed; there the law brakes with the
// overspeed's excess f sqrt(a_lat^2 - a_plan^2), at most f times what the car's U(v)
// leaves at the margin, and the steering gives that braking its room (lateral at most
// sqrt(a_max^2 - b^2)): ending the overspeed is what brings the car back into the
// envelope. (Continuous at the margin, where both are 0.)
//
// Which of the two gets U(v) first. Within the margin (steady-state a_lat <= a_plan)
// the steering does, up to the lateral a_plan: the braking is trimmed to
// sqrt(a_max^2 - a_steer^2) with a_steer = min(the feedback's lateral acceleration,
// a_plan), so it keeps at least min(b, sqrt(a_max^2 - a_plan^2)) (the backup still
// brakes), and the steering keeps the room that braking leaves. At the envelope's state
// (e = 0, mu = 0, in the model) the steering is the steady state and the trim never
// binds (f sqrt(a_plan^2 - a_lat^2) <= sqrt(a_max^2 - a_lat^2)), so the braking is the
// envelope's and the argument below holds unchanged. It binds only when the plant has
// left the backup's path, typically with the heading pointing out of a bend being
// entered: there the correction is what keeps the car in the lane, and it is cheap
// while the curvature is still low; braking first would leave the heading error to
// the part of the bend where U(v) has no lateral room to spare. Above the margin the
// overspeed braking goes first and the steering gets what it leaves. Braking harder
// than that there does not help: at a lateral acceleration near a_max, a braking b
// costs about b^2 / (2 a_max) of lateral authority at once, while the speed it takes
// off lowers v^2 kappa only by 2 v kappa b per second, so the outward drift grows.
// (With braking first, the country road at 14 s with dd-adaptive left the road at
// s = 1170 m; tests/sim/test_fallback_replay.cpp replays this law in such bends.) The input is
// then projected into the car's limits and U(v), so it is always finite and
// admissible.
//
// Why this is safe for dd-envelope (in the model): the previous plan's end state lies
// in the envelope (mu = 0, d in the Z_DD band of the narrowest lane ahead,
// v <= V(s)), and from there this law is the backup V(s) was computed for: steady-state
// steering at a constant d_b in the band, braking at least at the envelope's rate (its
// a_lat uses the actual |d| <= d_max), so by the envelope's comparison argument the
// speed stays below V(s) and the car stops inside the known road and the lane band,
// before s_known or an obstacle. Started from the measured state instead of the plan's
// end, it brakes earlier than the plan did.
// What it does not prove: the measured state need not lie in the envelope (a plan's
// first mpc.envelope.inner_from_s seconds are bound by the speed limits, not by V of
// the bends, and its first inner_brake_from_s seconds may brake harder than the backup),
// and the dynamic plant is not the model (tyre slip, the front tyres' drag,
// the steering held over a period): the feedback on d and mu absorbs that mismatch
// instead of accumulating it like stored inputs driven open loop, but no bound on it
// is proven. The fault-injection sweep (tests/sim) measures it. Where the lane narrows
// ahead, d_b is the band of the narrowest lane within the backup's stopping window
// (held_offset, the band the envelope's d_max is taken from), so the backup stays in
// every lane it passes before it stops.
#include "model/curvilinear.hpp"
#include "model/vehicle.hpp"
#include "mpc/mpc_config.hpp"
#include "road/road_view.hpp"

namespace advroad::mpc {

class BackupTracker {
 public:
  // brake_a_max: the a_max of U(v) the braking profile is computed for (the planning
  // a_max); brake_fraction: feasibility_brake_fraction.
  BackupTracker(const VehicleParams& car, const BackupConfig& gains, double brake_a_max, double brake_fraction,
                double ts)
      : car_(car), gains_(gains), brake_a_max_(brake_a_max), brake_fraction_(brake_fraction), ts_(ts) {}

  // The input at state x that holds the lateral offset d_b (clamped into the band of
  // the lane at x.s, a no-op for a d_b from held_offset while the car is in its window).
  // min_brake: braking [m/s^2] to keep at least where the steady state is within the
  // margin (the previous plan's braking at this node, FallbackPolicy): a plan may brake
  // harder than the profile in its first nodes, and a fallback that brakes less leaves
  // the car faster than the plan, whose later nodes then no longer fit.
  Input<double> input(const PathState<double>& x, double d_b, const RoadView& road, double min_brake = 0.0) const;

  // d_b clamped into Z_DD's band of `lane` (dd_offset_band; the lane's middle when the
  // car does not fit); 0 when d_b is not finite. For the backup's offset, `lane` is the
  // narrowest lane of its stopping window (narrowest_ahead).
  double held_offset(double d_b, const LaneWidths& lane) const;

  // The narrowest lane within Algorithm 1's stopping window from x (kmax_lookahead at
  // the planning a_max and `factor`, the lanes sampled every `step` m): the window the
  // envelope's band is taken from, and beyond the backup's stop.
  LaneWidths narrowest_ahead(const PathState<double>& x, const RoadView& road, double factor, double step) const;

  // The braking profile's deceleration (>= 0) at x: f sqrt(a_plan^2 - a_lat^2)
  // (above the margin, see the header comment).
  double braking(const PathState<double>& x, double kappa) const;

 private:
  // braking() for the steady state's lateral acceleration a_lat at x.
  double braking_at(double a_lat) const;

  // v^2 |kappa| / (1 - |d kappa|): the lateral acceleration of the steady state at x
  // (infinite beyond the road's centre of curvature).
  double steady_lateral(const PathState<double>& x, double kappa) const;

  VehicleParams car_;
  BackupConfig gains_;
  double brake_a_max_;
  double brake_fraction_;
  double ts_;
};

}  // namespace advroad::mpc
