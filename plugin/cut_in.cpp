#include "cut_in.hpp"

#include <algorithm>
#include <cmath>

#include "mpc/admissible.hpp"
#include "safeset/discriminating_domain.hpp"  // steady_state_policy

namespace advroad {
namespace {

// [s] the braking manoeuvre is compared with the leader's worst case at this spacing
// (the controller's period); [m] and this slack (rounding, the leader's projection).
constexpr double kCheckStepS = 0.05;
constexpr double kGapSlackM = 1e-3;

}  // namespace

bool can_keep_leader_gap(const mpc::PathLimit& limit, double rear_s, double speed, double brake) {
  if (!std::isfinite(limit.leader_s)) return true;
  mpc::PathLimit leader = limit;
  leader.stop_s = mpc::PathLimit::kNone;
  const double v = std::max(0.0, speed);
  const double ego_stop_t = v / brake, leader_stop_t = leader.leader_v / leader.leader_b;
  const double t_end = std::max(ego_stop_t, leader_stop_t) + kCheckStepS;
  for (double t = 0.0; t <= t_end; t += kCheckStepS) {
    const double tt = std::min(t, ego_stop_t);
    const double s = rear_s + v * tt - 0.5 * brake * tt * tt;
    if (s > leader.at(t) + kGapSlackM) return false;
  }
  return true;
}

std::optional<CutInEvent> CutInGuard::update(const TrafficSnapshot& seen, const mpc::PathLimit& limit, double rear_s,
                                             double front_s, double speed, double t) {
  const std::string leader = seen.leader ? seen.leader->id : std::string();
  const bool new_leader = !leader.empty() && leader != last_leader_;
  last_leader_ = leader;
  const bool violated = !leader.empty() && !can_keep_leader_gap(limit, rear_s, speed, plan_brake_);
  // Braking lasts while the leader it started for stays ahead with its gap violated;
  // a different leader takes over only as a new cut-in.
  braking_ = violated && (new_leader || braking_);
  if (!(violated && new_leader)) return std::nullopt;
  return CutInEvent{leader, t, seen.leader->rear_s - front_s, seen.leader->speed, speed};
}

// Braking as hard as U(v) allows: a cut-in leaves no plan and no backup profile to
// follow (the leader is already closer than any of them assumed), so every bit of
// deceleration the steering leaves goes into braking. The steering holds the lane:
// the steady state for the curvature at the car's offset, plus a correction of the
// heading and offset so the car does not drift while it brakes.
Input<double> cut_in_input(const PathState<double>& measured, const RoadView& road, const VehicleParams& car, double ts) {
  const double kappa = road.curvature(measured.s).kappa;
  const Input<double> steady = steady_state_policy(measured.d, kappa, car);
  const double v = std::max(0.0, measured.v);
  const double feedback = -measured.mu - std::atan(measured.d / std::max(v, 1.0));
  const double delta = std::isfinite(steady.delta + feedback) ? steady.delta + feedback : 0.0;
  // Full braking first (never past a standstill in one period); the projection trims
  // it to the budget the steering leaves.
  const double brake = std::max(car.accel_min, -v / ts);
  return project_to_admissible({delta, brake}, measured.v, car);
}

}  // namespace advroad
