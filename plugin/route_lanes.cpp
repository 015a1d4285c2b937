#include "route_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "model/error.hpp"
#include "id_list.hpp"

namespace advroad::sumo {

std::string lane_id(const std::string& edge, int index) { return edge + "_" + std::to_string(index); }

std::string junction_of_lane(const std::string& lane) {
  if (lane.empty() || lane[0] != ':') return "";
  const std::size_t index = lane.rfind('_');
  if (index == std::string::npos || index < 2) return "";
  const std::size_t link = lane.rfind('_', index - 1);
  if (link == std::string::npos || link < 2) return "";
  return lane.substr(1, link - 1);
}

double polyline_length(const std::vector<Point>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
  return length;
}

namespace {

int lane_index(const std::string& lane) { return std::stoi(lane.substr(lane.rfind('_') + 1)); }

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

RouteLanes::RouteLanes(SumoApi& sumo, std::vector<std::string> route_edges, int start_lane, std::string vclass,
                       const LaneChangeOptions& change_options)
    : sumo_(sumo), vclass_(std::move(vclass)), change_options_(change_options) {
  change_options_.validate();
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

std::vector<LaneLink> RouteLanes::allowed_links(const std::string& lane, const std::string& edge) {
  std::vector<LaneLink> out;
  for (const LaneLink& l : sumo_.lane_links(lane))
    if (on_edge(l.to_lane, edge) && allows(l.to_lane) && (l.via_lane.empty() || allows(l.via_lane))) out.push_back(l);
  return out;
}

int RouteLanes::goes_on(const std::vector<std::string>& route, std::size_t i, const std::string& lane) {
  if (i + 1 >= route.size()) return 1;
  const auto key = std::make_pair(i, lane);
  if (const auto it = goes_on_.find(key); it != goes_on_.end()) return it->second;
  int best = 0;
  for (const LaneLink& l : allowed_links(lane, route[i + 1])) best = std::max(best, goes_on(route, i + 1, l.to_lane));
  return goes_on_[key] = 1 + best;
}

std::optional<LaneLink> RouteLanes::connection(const std::vector<std::string>& route, std::size_t i, const std::string& lane) {
  std::vector<LaneLink> to_edge;
  for (const LaneLink& l : sumo_.lane_links(lane))
    if (on_edge(l.to_lane, route[i])) to_edge.push_back(l);
  if (to_edge.empty()) return std::nullopt;
  std::optional<LaneLink> best;
  int best_on = -1;
  for (const LaneLink& l : allowed_links(lane, route[i])) {
    const int on = goes_on(route, i, l.to_lane);
    if (on > best_on || (on == best_on && lane_index(l.to_lane) < lane_index(best->to_lane))) {
      best = l;
      best_on = on;
    }
  }
  if (best) return best;
  const LaneLink& first = to_edge.front();
  throw refused(lane, route[i - 1], route[i], allows(first.to_lane) ? first.via_lane : first.to_lane);
}

std::string RouteLanes::lane_leading_to(const std::vector<std::string>& route, std::size_t i, const std::string& lane) {
  const std::string& edge = route[i - 1];
  const int count = sumo_.edge_lane_count(edge), index = lane_index(lane);
  std::string best;
  std::tuple<int, int, int> best_rank{0, 0, 0};  // farthest on, fewest crossed, rightmost
  for (int other = 0; other < count; ++other) {
    const std::string candidate = lane_id(edge, other);
    if (other == index || !allows(candidate)) continue;
    const std::vector<LaneLink> links = allowed_links(candidate, route[i]);
    if (links.empty()) continue;
    const std::tuple<int, int, int> rank{goes_on(route, i - 1, candidate), -std::abs(other - index), -other};
    if (best.empty() || rank > best_rank) {
      best = candidate;
      best_rank = rank;
    }
  }
  return best;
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
  lanes_ = walk(route, start_lane, changes_);
  build_points();
}

bool RouteLanes::change_fits(const std::string& from, const std::string& to) {
  const int crossed = std::abs(lane_index(to) - lane_index(from));
  const double speed = std::max(sumo_.lane_max_speed(from), sumo_.lane_max_speed(to));
  return lane_change_length(change_options_, speed, crossed) + 2.0 * change_options_.margin_m <=
         polyline_length(sumo_.lane_shape(from));
}

std::vector<LaneSpan> RouteLanes::walk(const std::vector<std::string>& route, int start_lane, std::vector<LaneChange>& changes) {
  std::vector<LaneSpan> lanes;
  std::string lane = lane_id(route.front(), start_lane);
  lanes.push_back({lane, route.front(), 0.0});
  for (std::size_t i = 1; i < route.size(); ++i) {
    std::optional<LaneLink> link = connection(route, i, lane);
    const std::string other = lane_leading_to(route, i, lane);
    if (!link && other.empty())
      throw InputError("ego route is not connected: no connection from lane '" + lane + "' (edge '" + route[i - 1] +
                       "') to edge '" + route[i] + "'");
    // A change is needed here or later: made here, where the edge has room for it
    // and another lane goes on farther (as SUMO's drivers change to their best lane
    // early), and always where the lane does not lead on.
    const bool change_later = link && goes_on(route, i - 1, lane) < static_cast<int>(route.size() - (i - 1));
    const bool change_here = !link || (change_later && !other.empty() &&
                                       goes_on(route, i - 1, other) > goes_on(route, i - 1, lane) && change_fits(lane, other));
    if (change_here) {
      changes.push_back({route[i - 1], lane, other, route[i]});
      lane = other;
      lanes.push_back({lane, route[i - 1], 0.0});
      link = connection(route, i, lane);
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

LaneGeometry RouteLanes::geometry(const std::string& lane) {
  return {lane, sumo_.lane_shape(lane), sumo_.lane_width(lane) / 2.0, sumo_.lane_max_speed(lane)};
}

std::vector<PathPoint> RouteLanes::centre_points(const LaneSpan& span) {
  const LaneGeometry lane = geometry(span.lane);
  std::vector<PathPoint> points;
  for (const Point& p : lane.shape) points.push_back({p.x, p.y, lane.speed_limit, {lane.half_width, lane.half_width}});
  return points;
}

void RouteLanes::build_points() {
  points_.assign(lanes_.size(), {});
  std::size_t change = 0;
  double s = 0.0;
  for (std::size_t k = 0; k < lanes_.size(); ++k) {
    LaneSpan& span = lanes_[k];
    const bool changes_here = k + 1 < lanes_.size() && !span.edge.empty() && lanes_[k + 1].edge == span.edge;
    if (changes_here) {
      LaneSpan& next = lanes_[k + 1];
      const int crossed = std::abs(lane_index(next.lane) - lane_index(span.lane));
      const LaneChangePath path = plan_lane_change(geometry(span.lane), geometry(next.lane), lane_index(next.lane) > lane_index(span.lane),
                                                   crossed, span.edge, change_options_);
      points_[k] = path.on_from;
      points_[k + 1] = path.on_to;
      next.begin = path.to_split_m;
      changes_[change].start_s = s + path.start_m;
      changes_[change].end_s = s + path.end_m;
      ++change;
    } else if (points_[k].empty()) {
      points_[k] = centre_points(span);
    }
    std::vector<Point> xy;
    for (const PathPoint& p : points_[k]) xy.push_back({p.x, p.y});
    span.length = polyline_length(xy);
    s += span.length;
    total_length_ += span.length;
  }
}

void RouteLanes::use_band(const BandOptions& options, const std::vector<std::string>& junctions, double junction_e_max) {
  BandOptions with_areas = options;
  with_areas.areas.clear();
  with_areas.area_of.clear();
  std::map<std::string, int> area_index;
  for (const std::string& junction : junctions) {
    if (area_index.count(junction)) continue;
    BandArea area{.polygon = {}, .e_max = junction_e_max};
    for (const Point& p : sumo_.junction_shape(junction)) area.polygon.emplace_back(p.x, p.y);
    area_index[junction] = static_cast<int>(with_areas.areas.size());
    with_areas.areas.push_back(std::move(area));
  }
  std::vector<PathPoint> centre;
  std::vector<std::size_t> lane_of;  // per centre point
  for (std::size_t k = 0; k < lanes_.size(); ++k) {
    const std::vector<PathPoint>& points = points_[k];
    centre.insert(centre.end(), points.begin(), points.end());
    lane_of.insert(lane_of.end(), points.size(), k);
    const auto area = area_index.find(junction_of_lane(lanes_[k].lane));
    if (!area_index.empty()) with_areas.area_of.insert(with_areas.area_of.end(), points.size(), area == area_index.end() ? -1 : area->second);
  }
  const BandPath band = smooth_in_band(centre, with_areas);
  band_points_.clear();
  if (!band.smoothed) return;
  band_points_.resize(lanes_.size());
  for (std::size_t i = 0; i < band.points.size(); ++i) band_points_[lane_of[band.sources[i]]].push_back(band.points[i]);
}

std::vector<PathPoint> RouteLanes::read_until(double distance) {
  std::vector<PathPoint> points;
  while (next_ < lanes_.size() && length_read_ < distance) {
    const LaneSpan& span = lanes_[next_];
    const std::vector<PathPoint>& lane = band_points_.empty() ? points_[next_] : band_points_[next_];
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
