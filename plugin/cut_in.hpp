#pragma once
// Cut-ins (SPEC 8.2): a vehicle that enters the path ahead closer than the braking
// envelope allows (a cut-in, a merge) is outside the guarantee: the worst-case gap
// constraint is violated at the current state, so the NLP has no solution. The ego
// then brakes as hard as U(v) allows (cut_in_input) until the gap constraint can be
// kept again, and the event is counted.
#include <optional>
#include <string>

#include "model/curvilinear.hpp"
#include "model/vehicle.hpp"
#include "mpc/path_limit.hpp"
#include "road/road_view.hpp"
#include "traffic_view.hpp"

namespace advroad {

// Whether the ego's reference point, braking at `brake` [m/s^2] from (rear_s, speed)
// to a standstill, s(t) = rear_s + speed t - brake t^2 / 2, stays behind the
// leader's worst case, s(t) <= limit.at(t) for every t >= 0 (the limit's leader part;
// its stop line is not looked at). True without a leader.
bool can_keep_leader_gap(const mpc::PathLimit& limit, double rear_s, double speed, double brake);

struct CutInEvent {
  std::string leader_id;
  double t = 0.0;             // [s] simulation time
  double gap_m = 0.0;         // front bumper to the new leader's rear
  double leader_speed = 0.0;  // [m/s]
  double ego_speed = 0.0;     // [m/s]
};

class CutInGuard {
 public:
  // `plan_brake`: the braking the plan can count on [m/s^2] (what the NLP's U(v) leaves
  // on a straight): the gap constraint is violated when even that cannot keep it.
  explicit CutInGuard(double plan_brake) : plan_brake_(plan_brake) {}

  // One step's traffic and the limit derived from it (traffic_rules.hpp), the ego's
  // reference point and speed. A new leader (its id not the previous step's leader)
  // at a gap that cannot be kept starts a cut-in (returned); braking() holds while
  // that leader is still ahead and its gap still cannot be kept.
  std::optional<CutInEvent> update(const TrafficSnapshot& seen, const mpc::PathLimit& limit, double rear_s,
                                   double front_s, double speed, double t);
  bool braking() const { return braking_; }

 private:
  double plan_brake_;
  std::string last_leader_;
  bool braking_ = false;
};

// The input of a cut-in step: steering that holds the lane, braking at all that U(v)
// leaves after it (projected by mpc/admissible.hpp).
Input<double> cut_in_input(const PathState<double>& measured, const RoadView& road, const VehicleParams& car, double ts);

}  // namespace advroad
