#include "route_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "model/error.hpp"

namespace advroad::sumo {

std::string lane_id(const std::string& edge, int index) { return edge + "_" + std::to_string(index); }

double polyline_length(const std::vector<Point>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
  return length;
}

RouteLanes::RouteLanes(SumoApi& sumo, std::vector<std::string> route_edges, int start_lane) : sumo_(sumo) {
  plan(route_edges, start_lane);
}

void RouteLanes::plan(const std::vector<std::string>& route, int start_lane) {
  if (route.empty()) throw InputError("ego route is empty");
  const std::vector<std::string> ids = sumo_.edge_ids();
  const std::set<std::string> known(ids.begin(), ids.end());
  for (const std::string& edge : route)
    if (!known.count(edge)) throw InputError("ego route: edge '" + edge + "' is not in the network");
  const int lanes_on_first = sumo_.edge_lane_count(route.front());
  if (start_lane < 0 || start_lane >= lanes_on_first)
    throw InputError("ego lane " + std::to_string(start_lane) + " does not exist on edge '" + route.front() + "' (it has " +
                     std::to_string(lanes_on_first) + ")");
  std::string lane = lane_id(route.front(), start_lane);
  lanes_.push_back({lane, route.front(), 0.0});
  for (std::size_t i = 1; i < route.size(); ++i) {
    // Prefer a connection from the current lane; a real network may need another
    // lane of the same edge (a lane change the ego does not do), which is an error.
    const std::vector<LaneLink> links = sumo_.lane_links(lane);
    const auto link = std::find_if(links.begin(), links.end(), [&](const LaneLink& l) {
      return l.to_lane.rfind(route[i] + "_", 0) == 0 && l.to_lane.size() > route[i].size() + 1 &&
             l.to_lane.find('_', route[i].size() + 1) == std::string::npos;
    });
    if (link == links.end())
      throw InputError("ego route is not connected: no connection from lane '" + lane + "' (edge '" + route[i - 1] +
                       "') to edge '" + route[i] + "'");
    // Internal lanes may be split (a junction with an internal stop point): follow
    // them until the route's next edge. A split lane links either to the target
    // through the next internal lane, or to that internal lane directly.
    const std::string target = link->to_lane;
    std::string via = link->via_lane;
    for (int hops = 0; !via.empty() && via != target; ++hops) {
      if (hops > 16) throw InputError("ego route: the internal lanes after '" + lane + "' do not reach '" + target + "'");
      lanes_.push_back({via, "", 0.0});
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
    lane = link->to_lane;
    lanes_.push_back({lane, route[i], 0.0});
  }
  for (LaneSpan& span : lanes_) {
    span.length = polyline_length(sumo_.lane_shape(span.lane));
    total_length_ += span.length;
  }
}

std::vector<PathPoint> RouteLanes::read_until(double distance) {
  std::vector<PathPoint> points;
  while (next_ < lanes_.size() && length_read_ < distance) {
    const LaneSpan& span = lanes_[next_++];
    const double speed = sumo_.lane_max_speed(span.lane);
    const double half = sumo_.lane_width(span.lane) / 2.0;
    max_speed_ = std::max(max_speed_, speed);
    for (const Point& p : sumo_.lane_shape(span.lane)) points.push_back({p.x, p.y, speed, {half, half}});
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
