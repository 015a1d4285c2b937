#include "junction_obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "id_list.hpp"

namespace advroad {
namespace {

// [m] the outline is sampled at most this far apart (a corner between samples could
// otherwise reach into the band unseen).
constexpr double kOutlineStepM = 0.5;
// [m] a projection farther along s than this from the hint is a foot on another
// branch of the road.
constexpr double kFootWindowM = 30.0;

// Points along the rectangle's outline, corners included.
std::vector<sumo::Point> outline(const Footprint& f) {
  const double ux = std::cos(f.yaw), uy = std::sin(f.yaw);  // forward
  const double nx = -uy, ny = ux;                           // to the left
  const double hw = 0.5 * f.width;
  const sumo::Point corners[4] = {{f.front.x + nx * hw, f.front.y + ny * hw},
                                  {f.front.x - nx * hw, f.front.y - ny * hw},
                                  {f.front.x - ux * f.length - nx * hw, f.front.y - uy * f.length - ny * hw},
                                  {f.front.x - ux * f.length + nx * hw, f.front.y - uy * f.length + ny * hw}};
  std::vector<sumo::Point> points;
  for (int i = 0; i < 4; ++i) {
    const sumo::Point a = corners[i], b = corners[(i + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / kOutlineStepM)));
    for (int k = 0; k < n; ++k) points.push_back({a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n});
  }
  return points;
}

}  // namespace

std::optional<PathBlock> footprint_on_path(const Road& road, const Footprint& footprint, double band_half_width,
                                           double s_hint) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double in_begin = kInf, in_end = -kInf, all_begin = kInf, all_end = -kInf;
  bool left = false, right = false;
  double hint = s_hint;
  for (const sumo::Point& p : outline(footprint)) {
    const FrenetPose foot = road.project(p.x, p.y, footprint.yaw, hint);
    if (std::abs(foot.s - s_hint) > kFootWindowM) return std::nullopt;
    hint = foot.s;
    all_begin = std::min(all_begin, foot.s);
    all_end = std::max(all_end, foot.s);
    if (std::abs(foot.d) <= band_half_width) {
      in_begin = std::min(in_begin, foot.s);
      in_end = std::max(in_end, foot.s);
    }
    (foot.d > 0 ? left : right) = true;
  }
  PathBlock block;
  if (in_begin <= in_end) {
    block.begin_s = in_begin;
    block.end_s = in_end;
  } else if (left && right) {  // across the band with no sample inside it
    block.begin_s = all_begin;
    block.end_s = all_end;
  } else {
    return std::nullopt;
  }
  const FrenetPose front = road.project(footprint.front.x, footprint.front.y, footprint.yaw, block.begin_s);
  block.heading_cos = std::cos(front.mu);
  return block;
}

std::vector<std::string> junction_neighbour_lanes(sumo::SumoApi& api, const sumo::RouteLanes& lanes,
                                                  const std::string& approach_lane, const std::string& internal_lane) {
  std::vector<std::string> route;
  for (const sumo::LaneSpan& span : lanes.lanes()) route.push_back(span.lane);
  std::vector<std::string> out;
  const auto add = [&](const std::string& lane) {
    if (!lane.empty() && !contains(route, lane) && !contains(out, lane)) out.push_back(lane);
  };
  if (!approach_lane.empty())
    for (const sumo::LaneLink& link : api.lane_links(approach_lane)) {
      add(link.via_lane);
      if (link.via_lane.empty()) continue;
      for (const sumo::LaneLink& next : api.lane_links(link.via_lane))
        if (!next.via_lane.empty() && next.via_lane[0] == ':') add(next.via_lane);
    }
  for (const std::string& lane : api.lane_internal_foes(internal_lane)) add(lane);
  return out;
}

}  // namespace advroad
