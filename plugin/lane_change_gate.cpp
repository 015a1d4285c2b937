#include "lane_change_gate.hpp"

#include <algorithm>
#include <cmath>

#include "traffic_rules.hpp"

namespace advroad {
namespace {

// [m] the gaps are looked at only this far before a change (and at least the
// comfortable stopping distance): from farther, the ego meets other traffic.
constexpr double kGateRangeM = 60.0;

}  // namespace

LaneChangeGate::LaneOnPath LaneChangeGate::on_path(const std::string& lane, double offset_s) {
  const double length = api_.lane_length(lane);
  const double scale = length > 0 ? sumo::polyline_length(api_.lane_shape(lane)) / length : 1.0;
  return {lane, offset_s, scale};
}

LaneChangeGate::LaneChangeGate(sumo::SumoApi& api, const sumo::RouteLanes& lanes, const TrafficView& view,
                               std::string ego_id)
    : api_(api), ego_(std::move(ego_id)) {
  const std::vector<sumo::LaneSpan>& spans = lanes.lanes();
  for (const sumo::LaneChange& change : lanes.lane_changes()) {
    std::size_t to = 1;
    while (to < spans.size() && !(spans[to].lane == change.to_lane && spans[to - 1].lane == change.from_lane)) ++to;
    if (to == spans.size()) continue;
    Target target{change.start_s, {on_path(change.to_lane, view.lane_start_s(to) - spans[to].begin)}};
    // The edge before: its lanes linking into the target lane end where the edge's
    // first span starts, less the internal lane between.
    std::size_t first = to - 1;
    while (first > 0 && spans[first - 1].edge == change.edge) --first;
    std::size_t before = first;
    while (before > 0 && spans[before - 1].edge.empty()) --before;
    if (before > 0) {
      const std::string& edge = spans[before - 1].edge;
      for (int k = 0; k < api_.edge_lane_count(edge); ++k)
        for (const sumo::LaneLink& link : api_.lane_links(sumo::lane_id(edge, k))) {
          if (link.to_lane != change.to_lane) continue;
          const double via = link.via_lane.empty() ? 0.0 : sumo::polyline_length(api_.lane_shape(link.via_lane));
          const std::string lane = sumo::lane_id(edge, k);
          target.lanes.push_back(
              on_path(lane, view.lane_start_s(first) - via - sumo::polyline_length(api_.lane_shape(lane))));
        }
    }
    targets_.push_back(std::move(target));
  }
}

std::optional<double> LaneChangeGate::hold_s(const Scenario::Traffic& traffic, const VehicleParams& car, double rear_s,
                                             double speed) {
  blocker_.clear();
  const double front = rear_s + front_overhang(car);
  const auto next = std::find_if(targets_.begin(), targets_.end(), [&](const Target& t) { return t.start_s > front; });
  if (next == targets_.end()) return std::nullopt;
  const double comfortable = speed * speed / (2.0 * traffic.comfort_decel);
  const double stop_front = next->start_s - kStopLineMarginM;
  if (stop_front - front > std::max(kGateRangeM, comfortable + kGateRangeM / 2)) return std::nullopt;
  if (stop_front - front < comfortable) return std::nullopt;  // too late to stop: the change goes ahead
  if (gaps_hold(*next, traffic, car, rear_s, speed)) return std::nullopt;
  return stop_front - front_overhang(car);
}

bool LaneChangeGate::gaps_hold(const Target& target, const Scenario::Traffic& traffic, const VehicleParams& car,
                               double rear_s, double speed) {
  const double front = rear_s + front_overhang(car);
  const double back = rear_s + car.rear_to_centre - car.half_length();  // the rear bumper
  const double g0 = traffic.standstill_gap_m;
  const auto holds = [&](const LaneOnPath& lane, const std::string& id) {
    const double other_front = lane.offset_s + api_.vehicle_lane_position(id) * lane.scale;
    const double length = api_.vehicle_length(id), other_rear = other_front - length;
    const double v = std::max(0.0, api_.vehicle_speed(id));
    if (other_rear >= front) {  // ahead: the ego could stop behind its worst case
      const LeaderView leader{id, other_rear, v, length, api_.vehicle_decel(id), api_.vehicle_emergency_decel(id)};
      const double leader_stop = other_rear + v * v / (2.0 * leader_worst_decel(leader, traffic));
      return leader_stop - g0 - front >= speed * speed / (2.0 * traffic.comfort_decel);
    }
    if (other_front <= back)  // behind: at least its own stopping distance
      return back - other_front >= v * v / (2.0 * std::max(api_.vehicle_decel(id), 0.1)) + g0;
    return false;  // alongside
  };
  for (const LaneOnPath& lane : target.lanes)
    for (const std::string& id : api_.lane_vehicle_ids(lane.lane))
      if (id != ego_ && !holds(lane, id)) {
        blocker_ = id;
        return false;
      }
  return true;
}

}  // namespace advroad
