#include "ego_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hidden_internal_lanes.hpp"
#include "internal_lane_hold.hpp"
#include "model/error.hpp"

namespace advroad {
namespace {

constexpr const char* kEgoRoute = "advroad_ego_route";
// Insertion happens in the next step, later if the spot is occupied: 10 s at 0.05 s.
constexpr int kInsertionSteps = 200;
// The front is looked for on SUMO's lane and this many route lanes after it (SUMO
// holds the ego on the lane before a hidden one; lanes can be shorter than a step's travel).
constexpr std::ptrdiff_t kHiddenLanesAhead = 3;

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

void EgoBridge::push(const Plant& plant, const sumo::RouteLanes& lanes, double step_s) {
  SumoPlacement p = sumo_from_centre(plant.centre_pose(), car_.length);
  if (!std::isfinite(p.front.x) || !std::isfinite(p.front.y) || !std::isfinite(p.angle_deg))
    throw PlantDiverged("non-finite ego pose, not sent to SUMO");
  if (!move_onto_hidden_lane(p.front, plant.speed() * step_s, lanes)) {
    hold_on_internal_lane(p, lanes);
    api_.move_to_xy(ego_.id, "", 0, p.front.x, p.front.y, p.angle_deg, 1);
  }
  api_.set_previous_speed(ego_.id, plant.speed(), plant.longitudinal_acceleration());
}

// moveTo tells SUMO the lane and the position along it, nothing else: the ego keeps
// the lateral offset from the lane's centre it had when it left moveToXY (on the lane
// before), its angle is SUMO's own (from where its front and back are on its lanes),
// and SUMO's driver moves it on through the next step from the speed set here, which
// the step's travel subtracted here makes up for. So on such a lane SUMO does not
// follow the plant's lateral motion and heading (on Bologna's 4.45 m ':1_6_0' its
// front came within 0.2 m of the plant's, its angle within 4.3 degrees).
bool EgoBridge::move_onto_hidden_lane(sumo::Point front, double step_travel, const sumo::RouteLanes& lanes) {
  if (!hidden_lanes_) hidden_lanes_ = sumo::internal_lanes_hidden_from_xy(api_, lanes.lanes());
  if (hidden_lanes_->empty()) return false;
  const std::vector<sumo::LaneSpan>& spans = lanes.lanes();
  const std::string now = api_.vehicle_lane(ego_.id);
  const auto at = std::find_if(spans.begin(), spans.end(), [&](const sumo::LaneSpan& s) { return s.lane == now; });
  if (at == spans.end()) return false;
  for (auto it = at; it != spans.end() && it - at <= kHiddenLanesAhead; ++it) {
    if (!hidden_lanes_->count(it->lane)) continue;
    const std::vector<sumo::Point> shape = api_.lane_shape(it->lane);
    const std::optional<sumo::ShapeFoot> foot = sumo::foot_inside(shape, front);
    if (!foot || foot->distance > 0.5 * api_.lane_width(it->lane)) continue;
    std::string lane = it->lane;
    double pos = foot->along * api_.lane_length(lane) / sumo::polyline_length(shape) - step_travel;
    // The step's travel starts on the lane before (an internal lane of the same junction).
    if (pos < 0 && it != spans.begin() && std::prev(it)->edge.empty()) {
      lane = std::prev(it)->lane;
      pos += api_.lane_length(lane);
    }
    api_.move_to(ego_.id, lane, std::max(0.0, pos));
    return true;
  }
  return false;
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
