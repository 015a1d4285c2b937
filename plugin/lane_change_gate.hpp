#pragma once
// The gap rule before a lane change (SPEC 8.3). The change's place is fixed when
// the route is read (lane_change.hpp); the ego starts it only when the target
// lane's gaps hold, measured now:
// - its leader (the nearest vehicle ahead of the ego's front bumper on the target
//   lane): the ego could stop behind the leader's worst-case stopping point (SPEC
//   8.2) less g_0 at the comfortable rate, s_L + v_L^2 / (2 b_L) - g_0 - s_front >=
//   v^2 / (2 b_comfort);
// - its follower (behind the ego's rear bumper, on it or on a lane leading into it
//   from the route's previous edge): at least its own
//   stopping distance behind, s_rear - s_F >= v_F^2 / (2 b_F) + g_0 (b_F: its
//   driver's usual braking, SUMO's getDecel);
// - nobody alongside.
// Otherwise the change's start is a stop point, like a red stop line (stage
// constraints and the envelope's obstacle), while the ego can still stop before it
// at the comfortable rate; once it cannot (or its front is past the start) the
// change goes ahead, and the leader rule of the corridor (the union of both lanes)
// holds for whoever is ahead in it.
#include <optional>
#include <string>
#include <vector>

#include "model/vehicle.hpp"
#include "route_lanes.hpp"
#include "scenario.hpp"
#include "sumo_api.hpp"
#include "traffic_view.hpp"

namespace advroad {

class LaneChangeGate {
 public:
  LaneChangeGate(sumo::SumoApi& api, const sumo::RouteLanes& lanes, const TrafficView& view, std::string ego_id);

  // The reference point's stop (rear axle s) before the next change not yet
  // started, when its gaps do not hold and the ego can still stop comfortably
  // before it; none otherwise. `rear_s`, `speed`: the ego's reference point and speed.
  std::optional<double> hold_s(const Scenario::Traffic& traffic, const VehicleParams& car, double rear_s, double speed);
  // The vehicle that held the ego at the last call ("" when none).
  const std::string& blocker() const { return blocker_; }

 private:
  struct LaneOnPath {
    std::string lane;
    double offset_s = 0.0;  // path s of the lane's position 0
    double scale = 1.0;     // shape length / SUMO lane length
  };
  struct Target {
    double start_s = 0.0;  // the change's start on the path
    // The target lane, and the lanes of the route's previous edge that lead into it
    // (where its followers come from).
    std::vector<LaneOnPath> lanes;
  };
  LaneOnPath on_path(const std::string& lane, double offset_s);
  bool gaps_hold(const Target& target, const Scenario::Traffic& traffic, const VehicleParams& car, double rear_s,
                 double speed);

  sumo::SumoApi& api_;
  std::string ego_;
  std::vector<Target> targets_;
  std::string blocker_;
};

}  // namespace advroad
