#include "tight_bend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "road/road.hpp"

namespace advroad {

std::optional<TightBend> tightest_bend(const sumo::RouteLanes& lanes, double kappa_limit, double until_s, double step) {
  sumo::RouteLanes copy = lanes;
  const std::vector<PathPoint> points = copy.read_until(std::numeric_limits<double>::infinity());
  if (points.size() < 2) return std::nullopt;
  const Road road = Road::from_polyline(points);
  std::optional<TightBend> tightest;
  for (double s = road.start(); s <= std::min(road.length(), until_s); s += step) {
    const double kappa = road.curvature(s).kappa;
    if (std::abs(kappa) > kappa_limit && (!tightest || std::abs(kappa) > std::abs(tightest->kappa)))
      tightest = TightBend{.s = s, .kappa = kappa, .lane = {}, .lane_pos = 0.0};
  }
  if (!tightest) return std::nullopt;
  // The lane: the span whose share of the route's polyline length holds s (the
  // reference's length differs from the centre line's only by the band's shortcuts).
  double begin = road.start();
  for (const sumo::LaneSpan& span : lanes.lanes()) {
    tightest->lane = span.lane;
    tightest->lane_pos = span.begin + (tightest->s - begin);
    if (tightest->s < begin + span.length) break;
    begin += span.length;
  }
  return tightest;
}

}  // namespace advroad
