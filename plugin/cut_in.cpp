#include "cut_in.hpp"

#include <algorithm>
#include <cmath>

#include "mpc/admissible.hpp"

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
  std::optional<CutInEvent> event;
  if (violated && new_leader && !(braking_ && leader == braking_for_)) {
    event = CutInEvent{leader, t, seen.leader->rear_s - front_s, seen.leader->speed, speed};
    braking_for_ = leader;
  }
  braking_ = violated && leader == braking_for_;
  if (!braking_) braking_for_.clear();
  return event;
}

Input<double> cut_in_input(const PathState<double>& measured, const RoadView& road, const VehicleParams& car, double ts) {
  return failsafe_input(measured, road, car, ts);
}

}  // namespace advroad
