#include "tight_bend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "road/road.hpp"

namespace advroad {

std::vector<TightBend> bends_beyond(const sumo::RouteLanes& lanes, double kappa_limit, double until_s, double step) {
  sumo::RouteLanes copy = lanes;
  const std::vector<PathPoint> points = copy.read_until(std::numeric_limits<double>::infinity());
  if (points.size() < 2) return {};
  const Road road = Road::from_polyline(points);
  // The lane at s: the span whose share of the route's polyline length holds s (the
  // reference's length differs from the centre line's only by the band's shortcuts).
  const std::vector<sumo::LaneSpan>& spans = lanes.lanes();
  std::vector<TightBend> bends;
  std::size_t span = 0;
  double begin = road.start();
  for (double s = road.start(); s <= std::min(road.length(), until_s); s += step) {
    while (span + 1 < spans.size() && s >= begin + spans[span].length) begin += spans[span++].length;
    const double kappa = road.curvature(s).kappa;
    if (!(std::abs(kappa) > kappa_limit)) continue;
    const TightBend bend{.s = s, .kappa = kappa, .lane = spans[span].lane, .lane_pos = spans[span].begin + (s - begin)};
    if (bends.empty() || bends.back().lane != bend.lane || bends.back().s < begin)
      bends.push_back(bend);
    else if (std::abs(kappa) > std::abs(bends.back().kappa))
      bends.back() = bend;
  }
  return bends;
}

std::optional<TightBend> tightest_bend(const sumo::RouteLanes& lanes, double kappa_limit, double until_s, double step) {
  return tightest_bend(bends_beyond(lanes, kappa_limit, until_s, step));
}

std::optional<TightBend> tightest_bend(const std::vector<TightBend>& bends) {
  if (bends.empty()) return std::nullopt;
  return *std::max_element(bends.begin(), bends.end(),
                           [](const TightBend& a, const TightBend& b) { return std::abs(a.kappa) < std::abs(b.kappa); });
}

}  // namespace advroad
