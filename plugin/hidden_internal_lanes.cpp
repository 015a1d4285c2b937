#include "hidden_internal_lanes.hpp"

#include <algorithm>
#include <cmath>

namespace advroad::sumo {
namespace {

// The via lane of the link MSEdge::getInternalFollowingEdge takes from `edge` to
// `next_edge`: the first such link of the lowest-indexed lane that has one; "" when
// that link has no via lane or there is none.
std::string following_via(SumoApi& api, const std::string& edge, const std::string& next_edge) {
  const int count = api.edge_lane_count(edge);
  for (int k = 0; k < count; ++k)
    for (const LaneLink& link : api.lane_links(lane_id(edge, k)))
      if (edge_of_lane(link.to_lane) == next_edge) return link.via_lane;
  return "";
}

// The internal edges moveToXY searches between `edge` and `next_edge`.
std::set<std::string> searched_internal_edges(SumoApi& api, const std::string& edge, const std::string& next_edge) {
  std::set<std::string> searched;
  for (std::string at = edge;;) {
    const std::string via = following_via(api, at, next_edge);
    if (via.empty()) break;
    at = edge_of_lane(via);
    if (!searched.insert(at).second) break;  // a malformed network's loop
  }
  return searched;
}

}  // namespace

std::string edge_of_lane(const std::string& lane) {
  const std::size_t cut = lane.rfind('_');
  return cut == std::string::npos ? lane : lane.substr(0, cut);
}

std::set<std::string> internal_lanes_hidden_from_xy(SumoApi& api, const std::vector<LaneSpan>& spans) {
  std::set<std::string> hidden;
  for (std::size_t i = 0; i < spans.size();) {
    if (spans[i].edge.empty()) {  // the route starts inside a junction: nothing to walk from
      ++i;
      continue;
    }
    std::size_t next = i + 1;
    while (next < spans.size() && spans[next].edge.empty()) ++next;
    if (next == spans.size()) break;
    if (next > i + 1) {
      const std::set<std::string> searched = searched_internal_edges(api, spans[i].edge, spans[next].edge);
      for (std::size_t k = i + 1; k < next; ++k)
        if (!searched.count(edge_of_lane(spans[k].lane))) hidden.insert(spans[k].lane);
    }
    i = next;
  }
  return hidden;
}

std::optional<ShapeFoot> foot_inside(const std::vector<Point>& shape, Point point) {
  double best = INFINITY, best_along = 0.0, along = 0.0;
  for (std::size_t i = 1; i < shape.size(); ++i) {
    const double dx = shape[i].x - shape[i - 1].x, dy = shape[i].y - shape[i - 1].y, l2 = dx * dx + dy * dy;
    const double l = std::sqrt(l2);
    const double t = l2 > 0 ? std::clamp(((point.x - shape[i - 1].x) * dx + (point.y - shape[i - 1].y) * dy) / l2, 0.0, 1.0) : 0.0;
    const double dist = std::hypot(shape[i - 1].x + t * dx - point.x, shape[i - 1].y + t * dy - point.y);
    if (dist < best) best = dist, best_along = along + t * l;
    along += l;
  }
  if (!(best_along > 0.0 && best_along < along)) return std::nullopt;
  return ShapeFoot{best_along, best};
}

}  // namespace advroad::sumo
