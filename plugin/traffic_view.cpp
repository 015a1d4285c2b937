#include "traffic_view.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

namespace advroad {
namespace {

// [m] a stop line reported within this distance of a lane's end on the path is put
// at that end: SUMO measures along lane lengths, the path along lane shapes.
constexpr double kStopLineSnapM = 3.0;
// [m] a projected rear bumper farther than this from the lane estimate is a foot on
// another branch of the road (which may pass near itself): the estimate is kept.
constexpr double kFootCaptureM = 10.0;
// [m] a vehicle whose rear centre lies this far beyond the lane edge is not on the
// lane (SUMO lists it there; a scripted or sublane position beside it).
constexpr double kBesideLaneM = 1.0;
// [m/s^2] a foe's worst-case acceleration towards the junction (SUMO's default
// passenger accel): a car waiting near its line may start at any moment.
constexpr double kFoeAccel = 2.6;

// The time to cover `distance` from `speed` at kFoeAccel: d = v t + a t^2 / 2.
double time_to_cover(double distance, double speed) {
  if (distance <= 0) return 0.0;
  const double v = std::max(0.0, speed);
  return (std::sqrt(v * v + 2.0 * kFoeAccel * distance) - v) / kFoeAccel;
}

}  // namespace

TrafficView::TrafficView(sumo::SumoApi& api, const sumo::RouteLanes& lanes, std::string ego_id)
    : api_(api), lanes_(lanes), ego_(std::move(ego_id)) {
  double s = 0.0;
  std::string approach;
  for (const sumo::LaneSpan& span : lanes_.lanes()) {
    junction_lanes_.push_back(span.edge.empty() ? junction_neighbour_lanes(api_, lanes_, approach, span.lane)
                                                : std::vector<std::string>{});
    if (!span.edge.empty()) approach = span.lane;
    lane_start_.push_back(s);
    const double length = api_.lane_length(span.lane), shape = sumo::polyline_length(api_.lane_shape(span.lane));
    lane_scale_.push_back(length > 0 ? shape / length : 1.0);
    s += span.length;
  }
  lane_start_.push_back(s);
}

TrafficSnapshot TrafficView::observe(const Road& road, double front_s, double range) {
  TrafficSnapshot snapshot;
  snapshot.leader = find_leader(road, front_s, range);
  snapshot.signal = next_signal(front_s);
  const std::optional<NextLink> next = next_link(front_s);
  if (!next) return snapshot;
  snapshot.link_state = next->link.state;
  // Past the line the ego is in the junction, and clears it.
  if (snapshot.minor_link() && front_s < lane_start_[next->from + 1]) snapshot.minor = minor_link(*next);
  return snapshot;
}

// The link from the last edge lane at or before the front bumper to the route's next
// edge lane (through the junction's internal lanes).
std::optional<TrafficView::NextLink> TrafficView::next_link(double front_s) {
  const std::vector<sumo::LaneSpan>& spans = lanes_.lanes();
  std::size_t from = spans.size();
  for (std::size_t i = 0; i < spans.size() && lane_start_[i] <= front_s; ++i)
    if (!spans[i].edge.empty()) from = i;
  if (from == spans.size()) return std::nullopt;
  std::size_t to = from + 1;
  while (to < spans.size() && spans[to].edge.empty()) ++to;
  if (to == spans.size()) return std::nullopt;
  for (const sumo::LaneLink& link : api_.lane_links(spans[from].lane))
    if (link.to_lane == spans[to].lane) return NextLink{from, to, link};
  return std::nullopt;
}

MinorLinkView TrafficView::minor_link(const NextLink& next) {
  MinorLinkView view;
  view.state = next.link.state;
  view.from_lane = lanes_.lanes()[next.from].lane;
  view.stop_line_s = lane_start_[next.from + 1];
  view.speed_limit = api_.lane_max_speed(view.from_lane);
  std::tie(view.foe_arrival_s, view.foe_id) = foe_arrival(next);
  return view;
}

// The soonest foe: on the approaches with right of way over the ego's link (SUMO's
// foe links), or already on an internal lane crossing the ego's.
std::pair<double, std::string> TrafficView::foe_arrival(const NextLink& next) {
  std::pair<double, std::string> soonest{std::numeric_limits<double>::infinity(), ""};
  const std::vector<sumo::LaneSpan>& spans = lanes_.lanes();
  for (const std::string& lane : api_.lane_foes(spans[next.from].lane, spans[next.to].lane)) {
    const double length = api_.lane_length(lane);
    for (const std::string& id : api_.lane_vehicle_ids(lane)) {
      if (id == ego_) continue;
      const double t = time_to_cover(length - api_.vehicle_lane_position(id), api_.vehicle_speed(id));
      if (t < soonest.first) soonest = {t, id};
    }
  }
  if (!next.link.via_lane.empty())
    for (const std::string& lane : api_.lane_internal_foes(next.link.via_lane))
      for (const std::string& id : api_.lane_vehicle_ids(lane))
        if (id != ego_) return {0.0, id};
  return soonest;
}

// The route's lanes overlapping [front_s, front_s + range] (and the one behind, whose
// vehicles may reach over the ego's front), nearest rear bumper ahead of the front.
std::optional<LeaderView> TrafficView::find_leader(const Road& road, double front_s, double range) {
  const std::vector<sumo::LaneSpan>& spans = lanes_.lanes();
  std::optional<LeaderView> best;
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (lane_start_[i + 1] < front_s - 10.0) continue;
    if (lane_start_[i] > front_s + range || (best && lane_start_[i] > best->rear_s)) break;
    for (const std::string& id : api_.lane_vehicle_ids(spans[i].lane)) {
      if (id == ego_) continue;
      // A span after a lane change's middle starts `begin` metres into its lane.
      const double front_hint = lane_start_[i] + api_.vehicle_lane_position(id) * lane_scale_[i] - spans[i].begin;
      if (front_hint <= front_s) continue;  // behind the ego (or beside it)
      const double length = api_.vehicle_length(id);
      if (best && front_hint - length > best->rear_s + 5.0) continue;
      const std::optional<double> rear = rear_on_path(road, id, length, front_hint - length);
      if (!rear || *rear > front_s + range || (best && *rear >= best->rear_s)) continue;
      best = LeaderView{id, *rear, api_.vehicle_speed(id), length, 0.0, 0.0};
    }
  }
  const double until = std::min(front_s + range, best ? best->rear_s : std::numeric_limits<double>::infinity());
  if (std::optional<LeaderView> blocker = junction_blocker(road, front_s, until)) best = std::move(blocker);
  if (best) {
    best->decel = api_.vehicle_decel(best->id);
    best->emergency_decel = api_.vehicle_emergency_decel(best->id);
  }
  return best;
}

// The nearest vehicle on the junction lanes beside the route's internal lanes whose
// footprint stands in the path ahead of the front bumper and before `until_s`, as a
// leader at the near end of the part in the path, moving at its speed along it.
std::optional<LeaderView> TrafficView::junction_blocker(const Road& road, double front_s, double until_s) {
  const std::vector<sumo::LaneSpan>& spans = lanes_.lanes();
  std::optional<LeaderView> best;
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (junction_lanes_[i].empty() || lane_start_[i + 1] < front_s - 10.0) continue;
    if (lane_start_[i] > until_s) break;
    const double hint = lane_start_[i] + 0.5 * spans[i].length;
    if (hint < road.start() || hint > road.length()) continue;
    for (const std::string& lane : junction_lanes_[i])
      for (const std::string& id : api_.lane_vehicle_ids(lane)) {
        if (id == ego_) continue;
        if (band_half_width_ < 0) band_half_width_ = 0.5 * api_.type_width(api_.vehicle_type(ego_)) + kJunctionBandMarginM;
        const Footprint footprint{api_.vehicle_front(id), sumo::yaw_from_sumo_angle(api_.vehicle_angle_deg(id)),
                                  api_.vehicle_length(id), api_.type_width(api_.vehicle_type(id))};
        const std::optional<PathBlock> block = footprint_on_path(road, footprint, band_half_width_, hint);
        if (!block || block->begin_s <= front_s || block->begin_s > until_s) continue;
        if (best && block->begin_s >= best->rear_s) continue;
        const double speed = std::max(0.0, api_.vehicle_speed(id) * block->heading_cos);
        best = LeaderView{id, block->begin_s, speed, block->end_s - block->begin_s, 0.0, 0.0};
      }
  }
  return best;
}

// The rear bumper projected onto the road where the road is loaded (exact in path
// coordinates), else the lane estimate; none when it lies beside the lane.
std::optional<double> TrafficView::rear_on_path(const Road& road, const std::string& id, double length,
                                                double hint) const {
  if (hint < road.start() || hint > road.length()) return hint;
  const sumo::Point front = api_.vehicle_front(id);
  const double yaw = sumo::yaw_from_sumo_angle(api_.vehicle_angle_deg(id));
  const double x = front.x - length * std::cos(yaw), y = front.y - length * std::sin(yaw);
  const FrenetPose foot = road.project(x, y, yaw, hint);
  if (std::abs(foot.s - hint) > kFootCaptureM) return hint;  // a foot on another branch of the road
  const LaneWidths lane = road.widths(foot.s);
  if (foot.d > lane.left + kBesideLaneM || -foot.d > lane.right + kBesideLaneM) return std::nullopt;
  return foot.s;
}

std::optional<SignalView> TrafficView::next_signal(double front_s) {
  const std::vector<sumo::NextSignal> signals = api_.vehicle_next_signals(ego_);
  if (signals.empty()) return std::nullopt;
  const sumo::NextSignal& next = signals.front();
  double stop_line = front_s + next.distance;
  // A stop line is the end of a lane before a junction's internal lane.
  const std::vector<sumo::LaneSpan>& spans = lanes_.lanes();
  for (std::size_t i = 0; i + 1 < spans.size(); ++i)
    if (spans[i + 1].edge.empty() && !spans[i].edge.empty() && std::abs(lane_start_[i + 1] - stop_line) < kStopLineSnapM) {
      stop_line = lane_start_[i + 1];
      break;
    }
  return SignalView{next.tls_id, next.state, stop_line};
}

}  // namespace advroad
