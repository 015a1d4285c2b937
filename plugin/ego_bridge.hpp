#pragma once
// The ego between the plant and SUMO: inserting it, and the pose and speed
// conversions both ways. SUMO places a vehicle by its front bumper with an angle in
// degrees from north, clockwise; the plant by its centre with a heading in radians
// from x, counter-clockwise.
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "ego_vehicle.hpp"
#include "model/vehicle.hpp"
#include "route_lanes.hpp"
#include "road/pose.hpp"
#include "scenario.hpp"
#include "sim/plant.hpp"
#include "sumo_api.hpp"

namespace advroad {

// SUMO's placement of a vehicle: front bumper centre and angle [deg from north, clockwise, in [0, 360)].
struct SumoPlacement {
  sumo::Point front;
  double angle_deg = 0.0;
};

Pose2 centre_from_sumo(const SumoPlacement& placement, double length);
SumoPlacement sumo_from_centre(const Pose2& centre, double length);

class EgoBridge {
 public:
  EgoBridge(sumo::SumoApi& api, const Scenario::Ego& ego, EgoVehicle vehicle, const VehicleParams& car)
      : api_(api), ego_(ego), vehicle_(std::move(vehicle)), car_(car) {}

  // Adds the ego (its vType and route: ego_vehicle.hpp) and steps SUMO until it is in;
  // returns the steps taken. SUMO's driver is switched off: the controller decides.
  // InputError naming `scenario_file` when SUMO has not inserted it within 200 steps.
  int insert(const std::string& scenario_file);

  // The ego's centre pose as SUMO has it.
  Pose2 centre_pose();
  // Moves the ego to the plant's pose (moveToXY, keepRoute = 1) with the plant's
  // speed and acceleration, held back for one step on an internal lane where SUMO
  // needs it (internal_lane_hold.hpp; `lanes`: the route's lanes); on an internal
  // lane moveToXY does not search (hidden_internal_lanes.hpp) with moveTo instead,
  // a step's travel (`step_s` at the plant's speed) short of the plant's front:
  // SUMO's own driver moves a vehicle placed so through the step.
  // PlantDiverged for a non-finite pose (never sent).
  void push(const Plant& plant, const sumo::RouteLanes& lanes, double step_s);
  std::string lane() { return api_.vehicle_lane(ego_.id); }
  void remove() { api_.remove_vehicle(ego_.id); }
  const std::string& id() const { return ego_.id; }

 private:
  // Moves `front` back along the heading where internal_lane_pos_to_show says so.
  void hold_on_internal_lane(SumoPlacement& placement, const sumo::RouteLanes& lanes);
  // Places the ego with moveTo when `front` is on an internal lane of the route that
  // moveToXY does not search, at or just after SUMO's lane; false (nothing sent) otherwise.
  bool move_onto_hidden_lane(sumo::Point front, double step_travel, const sumo::RouteLanes& lanes);

  sumo::SumoApi& api_;
  const Scenario::Ego& ego_;
  EgoVehicle vehicle_;
  VehicleParams car_;
  std::optional<std::set<std::string>> hidden_lanes_;  // of the route, found at the first push
};

}  // namespace advroad
