#include "route_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "model/error.hpp"

namespace advroad::sumo {

std::string lane_id(const std::string& edge, int index) { return edge + "_" + std::to_string(index); }

double polyline_length(const std::vector<Point>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
  return length;
}

namespace {

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool on_edge(const std::string& lane, const std::string& edge) {
  return lane.rfind(edge + "_", 0) == 0 && lane.size() > edge.size() + 1 && lane.find('_', edge.size() + 1) == std::string::npos;
}

}  // namespace

bool lane_allows(SumoApi& sumo, const std::string& lane, const std::string& vclass) {
  if (vclass == "ignoring") return true;
  const std::vector<std::string> allowed = sumo.lane_allowed(lane);
  if (!allowed.empty()) return contains(allowed, vclass);
  return !contains(sumo.lane_disallowed(lane), vclass);  // SUMO lists nothing as allowed for a lane open to all
}

std::string lane_permissions(SumoApi& sumo, const std::string& lane) {
  const std::vector<std::string> allowed = sumo.lane_allowed(lane), disallowed = sumo.lane_disallowed(lane);
  if (allowed.empty()) return disallowed.empty() ? "every class" : "no class";
  if (allowed.size() <= disallowed.size()) return fmt::format("only {}", fmt::join(allowed, " "));
  return fmt::format("all but {}", fmt::join(disallowed, " "));
}

RouteLanes::RouteLanes(SumoApi& sumo, std::vector<std::string> route_edges, int start_lane, std::string vclass)
    : sumo_(sumo), vclass_(std::move(vclass)) {
  plan(route_edges, start_lane);
}

void RouteLanes::check_start_lane(const std::string& edge, int start_lane) {
  const int lanes_on_first = sumo_.edge_lane_count(edge);
  if (start_lane < 0 || start_lane >= lanes_on_first)
    throw InputError("ego lane " + std::to_string(start_lane) + " does not exist on edge '" + edge + "' (it has " +
                     std::to_string(lanes_on_first) + ")");
  const std::string lane = lane_id(edge, start_lane);
  if (allows(lane)) return;
  std::vector<int> others;
  for (int i = 0; i < lanes_on_first; ++i)
    if (allows(lane_id(edge, i))) others.push_back(i);
  throw InputError(fmt::format("the ego's lane '{}' (edge '{}', ego.lane {}) does not allow vehicle class '{}', it allows {}; {}",
                               lane, edge, start_lane, vclass_, lane_permissions(sumo_, lane),
                               others.empty() ? fmt::format("no lane of edge '{}' does", edge)
                                              : fmt::format("ego.lane {} does", fmt::join(others, " or "))));
}

std::optional<LaneLink> RouteLanes::connection(const std::string& lane, const std::string& from_edge, const std::string& edge) {
  std::vector<LaneLink> to_edge;
  for (const LaneLink& l : sumo_.lane_links(lane))
    if (on_edge(l.to_lane, edge)) to_edge.push_back(l);
  if (to_edge.empty()) return std::nullopt;
  for (const LaneLink& l : to_edge)
    if (allows(l.to_lane) && (l.via_lane.empty() || allows(l.via_lane))) return l;
  const LaneLink& first = to_edge.front();
  throw refused(lane, from_edge, edge, allows(first.to_lane) ? first.via_lane : first.to_lane);
}

std::string RouteLanes::lane_leading_to(const std::string& edge, const std::string& lane, const std::string& next_edge) {
  const int count = sumo_.edge_lane_count(edge);
  const int index = std::stoi(lane.substr(lane.rfind('_') + 1));
  for (int offset = 1; offset < count; ++offset)
    for (const int other : {index - offset, index + offset}) {
      if (other < 0 || other >= count || !allows(lane_id(edge, other))) continue;
      for (const LaneLink& l : sumo_.lane_links(lane_id(edge, other)))
        if (on_edge(l.to_lane, next_edge) && allows(l.to_lane) && (l.via_lane.empty() || allows(l.via_lane)))
          return lane_id(edge, other);
    }
  return "";
}

InputError RouteLanes::refused(const std::string& lane, const std::string& from_edge, const std::string& edge,
                               const std::string& refusing) {
  return InputError(fmt::format("ego route cannot be driven by vehicle class '{}': from lane '{}' (edge '{}') to edge '{}' "
                                "it passes lane '{}', which allows {}",
                                vclass_, lane, from_edge, edge, refusing, lane_permissions(sumo_, refusing)));
}

void RouteLanes::plan(const std::vector<std::string>& route, int start_lane) {
  if (route.empty()) throw InputError("ego route is empty");
  const std::vector<std::string> ids = sumo_.edge_ids();
  const std::set<std::string> known(ids.begin(), ids.end());
  for (const std::string& edge : route)
    if (!known.count(edge)) throw InputError("ego route: edge '" + edge + "' is not in the network");
  check_start_lane(route.front(), start_lane);
  std::vector<LaneChange> changes;
  lanes_ = walk(route, start_lane, changes);
  if (!changes.empty()) throw InputError(lane_change_message(route, start_lane, changes));
  for (LaneSpan& span : lanes_) {
    span.length = polyline_length(sumo_.lane_shape(span.lane));
    total_length_ += span.length;
  }
}

std::vector<LaneSpan> RouteLanes::walk(const std::vector<std::string>& route, int start_lane, std::vector<LaneChange>& changes) {
  std::vector<LaneSpan> lanes;
  std::string lane = lane_id(route.front(), start_lane);
  lanes.push_back({lane, route.front(), 0.0});
  for (std::size_t i = 1; i < route.size(); ++i) {
    std::optional<LaneLink> link = connection(lane, route[i - 1], route[i]);
    if (!link) {
      const std::string other = lane_leading_to(route[i - 1], lane, route[i]);
      if (other.empty())
        throw InputError("ego route is not connected: no connection from lane '" + lane + "' (edge '" + route[i - 1] +
                         "') to edge '" + route[i] + "'");
      changes.push_back({route[i - 1], lane, other, route[i]});
      lane = other;
      lanes.push_back({lane, route[i - 1], 0.0});
      link = connection(lane, route[i - 1], route[i]);
    }
    // Internal lanes may be split (a junction with an internal stop point): follow
    // them until the route's next edge. A split lane links either to the target
    // through the next internal lane, or to that internal lane directly.
    const std::string target = link->to_lane;
    std::string via = link->via_lane;
    for (int hops = 0; !via.empty() && via != target; ++hops) {
      if (hops > 16) throw InputError("ego route: the internal lanes after '" + lane + "' do not reach '" + target + "'");
      if (!allows(via)) throw refused(lane, route[i - 1], route[i], via);
      lanes.push_back({via, "", 0.0});
      std::string onward;
      for (const LaneLink& l : sumo_.lane_links(via)) {
        if (l.to_lane == target) {
          onward = l.via_lane;
          break;
        }
        if (!l.to_lane.empty() && l.to_lane[0] == ':') onward = l.to_lane;
      }
      via = onward;
    }
    lane = target;
    lanes.push_back({lane, route[i], 0.0});
  }
  return lanes;
}

std::string RouteLanes::lane_change_message(const std::vector<std::string>& route, int start_lane,
                                            const std::vector<LaneChange>& changes) {
  std::vector<std::string> where;
  for (const LaneChange& c : changes)
    where.push_back(fmt::format("on edge '{}' from lane '{}' to lane '{}' (for edge '{}')", c.edge, c.from_lane, c.to_lane,
                                c.next_edge));
  // A start lane from which the route needs no change, if there is one.
  std::string advice = fmt::format("no lane of edge '{}' drives it without one", route.front());
  for (int k = 0; k < sumo_.edge_lane_count(route.front()); ++k) {
    if (k == start_lane || !allows(lane_id(route.front(), k))) continue;
    std::vector<LaneChange> other;
    try {
      walk(route, k, other);
    } catch (const InputError&) {
      continue;
    }
    if (other.empty()) {
      advice = fmt::format("ego.lane {} drives it without one", k);
      break;
    }
  }
  return fmt::format("ego route needs {} lane change{}, which the ego does not make yet: {}; {}", changes.size(),
                     changes.size() == 1 ? "" : "s", fmt::join(where, ", "), advice);
}

std::vector<PathPoint> RouteLanes::centre_points(const LaneSpan& span) {
  const double speed = sumo_.lane_max_speed(span.lane);
  const double half = sumo_.lane_width(span.lane) / 2.0;
  std::vector<PathPoint> points;
  for (const Point& p : sumo_.lane_shape(span.lane)) points.push_back({p.x, p.y, speed, {half, half}});
  return points;
}

void RouteLanes::use_band(const BandOptions& options) {
  std::vector<PathPoint> centre;
  std::vector<std::size_t> lane_of;  // per centre point
  for (std::size_t k = 0; k < lanes_.size(); ++k) {
    const std::vector<PathPoint> points = centre_points(lanes_[k]);
    centre.insert(centre.end(), points.begin(), points.end());
    lane_of.insert(lane_of.end(), points.size(), k);
  }
  const BandPath band = smooth_in_band(centre, options);
  band_points_.clear();
  if (!band.smoothed) return;
  band_points_.resize(lanes_.size());
  for (std::size_t i = 0; i < band.points.size(); ++i) band_points_[lane_of[band.sources[i]]].push_back(band.points[i]);
}

std::vector<PathPoint> RouteLanes::read_until(double distance) {
  std::vector<PathPoint> points;
  while (next_ < lanes_.size() && length_read_ < distance) {
    const LaneSpan& span = lanes_[next_];
    const std::vector<PathPoint> lane = band_points_.empty() ? centre_points(span) : band_points_[next_];
    ++next_;
    max_speed_ = std::max(max_speed_, sumo_.lane_max_speed(span.lane));
    points.insert(points.end(), lane.begin(), lane.end());
    length_read_ += span.length;
  }
  return points;
}

double RouteLanes::distance_to_edge(const std::string& edge) const {
  double s = 0.0;
  for (const LaneSpan& span : lanes_) {
    if (span.edge == edge) return s;
    s += span.length;
  }
  return -1.0;
}

}  // namespace advroad::sumo
