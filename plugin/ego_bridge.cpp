#include "ego_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "internal_lane_hold.hpp"
#include "model/error.hpp"

namespace advroad {
namespace {

constexpr const char* kEgoRoute = "advroad_ego_route";
// Insertion happens in the next step, later if the spot is occupied: 10 s at 0.05 s.
constexpr int kInsertionSteps = 200;

// The lane before `lane` on the route's lanes ("" when `lane` is not among them or first).
std::string lane_before(const std::vector<sumo::LaneSpan>& spans, const std::string& lane) {
  const auto at = std::find_if(spans.begin(), spans.end(), [&](const sumo::LaneSpan& s) { return s.lane == lane; });
  for (auto it = at; it != spans.begin() && at != spans.end();)
    if ((--it)->lane != lane) return it->lane;
  return "";
}

}  // namespace

Pose2 centre_from_sumo(const SumoPlacement& p, double length) {
  const double yaw = sumo::yaw_from_sumo_angle(p.angle_deg);
  return {p.front.x - 0.5 * length * std::cos(yaw), p.front.y - 0.5 * length * std::sin(yaw), yaw};
}

SumoPlacement sumo_from_centre(const Pose2& c, double length) {
  const double x = c.x + 0.5 * length * std::cos(c.heading), y = c.y + 0.5 * length * std::sin(c.heading);
  const double angle = 90.0 - c.heading * 180.0 / std::numbers::pi;
  return {{x, y}, std::fmod(std::fmod(angle, 360.0) + 360.0, 360.0)};
}

int EgoBridge::insert(const std::string& scenario_file) {
  api_.add_route(kEgoRoute, vehicle_.route);
  api_.add_vehicle(ego_.id, kEgoRoute, vehicle_.type, ego_.depart_pos, ego_.depart_speed, ego_.lane);
  for (int step = 1; step <= kInsertionSteps; ++step) {
    api_.step();
    const std::vector<std::string> ids = api_.vehicle_ids();
    if (std::find(ids.begin(), ids.end(), ego_.id) != ids.end()) {
      api_.set_speed_mode(ego_.id, 0);  // the controller decides, not SUMO's driver
      api_.set_lane_change_mode(ego_.id, 0);
      return step;
    }
  }
  throw InputError(scenario_file + ": SUMO did not insert the ego within 10 s (is the start of edge '" + vehicle_.route.front() +
                   "' blocked?)");
}

Pose2 EgoBridge::centre_pose() {
  return centre_from_sumo({api_.vehicle_front(ego_.id), api_.vehicle_angle_deg(ego_.id)}, car_.length);
}

void EgoBridge::push(const Plant& plant, const sumo::RouteLanes& lanes) {
  SumoPlacement p = sumo_from_centre(plant.centre_pose(), car_.length);
  if (!std::isfinite(p.front.x) || !std::isfinite(p.front.y) || !std::isfinite(p.angle_deg))
    throw PlantDiverged("non-finite ego pose, not sent to SUMO");
  hold_on_internal_lane(p, lanes);
  api_.move_to_xy(ego_.id, "", 0, p.front.x, p.front.y, p.angle_deg, 1);
  api_.set_previous_speed(ego_.id, plant.speed(), plant.longitudinal_acceleration());
}

void EgoBridge::hold_on_internal_lane(SumoPlacement& p, const sumo::RouteLanes& lanes) {
  const std::string lane = api_.vehicle_lane(ego_.id);
  if (lane.empty() || lane.front() != ':') return;
  const double prev_pos = api_.vehicle_lane_position(ego_.id);
  if (prev_pos >= car_.length) return;
  const std::string behind = lane_before(lanes.lanes(), lane);
  const double shape_length = sumo::polyline_length(api_.lane_shape(lane));
  if (behind.empty() || shape_length <= 0.0) return;
  // SUMO's lane positions run along the lane's length, which an imported network may
  // give unlike its shape's.
  const double pos_per_m = api_.lane_length(lane) / shape_length;
  const double heading = sumo::yaw_from_sumo_angle(p.angle_deg);
  const double ux = std::cos(heading), uy = std::sin(heading);
  const sumo::Point now = api_.vehicle_front(ego_.id);
  const double new_pos = prev_pos + ((p.front.x - now.x) * ux + (p.front.y - now.y) * uy) * pos_per_m;
  const double shown = internal_lane_pos_to_show({prev_pos, new_pos, car_.length, api_.lane_length(behind)});
  const double back_m = (new_pos - shown) / pos_per_m;
  p.front.x -= back_m * ux;
  p.front.y -= back_m * uy;
}

}  // namespace advroad
