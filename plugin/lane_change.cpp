#include "lane_change.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "model/error.hpp"
#include "route_lanes.hpp"

namespace advroad::sumo {
namespace {

// [m] at most between the samples of a change (finer for short changes).
constexpr double kSampleSpacingM = 1.0;
constexpr int kMinSamples = 20;

// Cumulative arc length at each vertex.
std::vector<double> arc_lengths(const std::vector<Point>& shape) {
  std::vector<double> s(shape.size(), 0.0);
  for (std::size_t i = 1; i < shape.size(); ++i)
    s[i] = s[i - 1] + std::hypot(shape[i].x - shape[i - 1].x, shape[i].y - shape[i - 1].y);
  return s;
}

PathPoint lane_point(const Point& p, const LaneGeometry& lane) {
  return {p.x, p.y, lane.speed_limit, {lane.half_width, lane.half_width}};
}

}  // namespace

void LaneChangeOptions::validate() const {
  if (!(std::isfinite(duration_s) && duration_s >= 2.0))
    throw InputError(fmt::format("lane change duration {} s must be at least 2 s", duration_s));
  if (!(std::isfinite(min_length_m) && min_length_m > 0))
    throw InputError(fmt::format("lane change minimum length {} m must be > 0", min_length_m));
  if (!(std::isfinite(margin_m) && margin_m >= 0)) throw InputError(fmt::format("lane change margin {} m must be >= 0", margin_m));
}

double smoothstep5(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}
double smoothstep5_d1(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return 30.0 * t * t * (1.0 - t) * (1.0 - t);
}
double smoothstep5_d2(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t);
}

Point point_along(const std::vector<Point>& shape, double distance) {
  if (shape.empty()) return {};
  double walked = 0.0;
  for (std::size_t i = 1; i < shape.size(); ++i) {
    const double step = std::hypot(shape[i].x - shape[i - 1].x, shape[i].y - shape[i - 1].y);
    if (walked + step >= distance && step > 0) {
      const double f = std::clamp((distance - walked) / step, 0.0, 1.0);
      return {shape[i - 1].x + f * (shape[i].x - shape[i - 1].x), shape[i - 1].y + f * (shape[i].y - shape[i - 1].y)};
    }
    walked += step;
  }
  return shape.back();
}

double lane_change_length(const LaneChangeOptions& options, double speed_limit, int lanes_crossed) {
  return std::max(options.duration_s * speed_limit, options.min_length_m) * std::max(1, lanes_crossed);
}

LaneChangePath plan_lane_change(const LaneGeometry& from, const LaneGeometry& to, bool to_left, int lanes_crossed,
                                const std::string& edge, const LaneChangeOptions& options) {
  const double length_a = polyline_length(from.shape), length_b = polyline_length(to.shape);
  const double change = lane_change_length(options, std::max(from.speed_limit, to.speed_limit), lanes_crossed);
  if (change + 2.0 * options.margin_m > length_a || !(length_b > 0))
    throw InputError(fmt::format("edge '{}' is {:.1f} m long, too short for the lane change from lane '{}' to lane '{}' "
                                 "({:.1f} m and {:.0f} m at either end)",
                                 edge, length_a, from.lane, to.lane, change, options.margin_m));
  LaneChangePath path;
  path.start_m = options.margin_m;
  path.end_m = path.start_m + change;
  const double to_scale = length_b / length_a;  // position on B at the same fraction of its length
  const double middle = 0.5 * (path.start_m + path.end_m);
  path.to_split_m = middle * to_scale;

  const std::vector<double> s_a = arc_lengths(from.shape), s_b = arc_lengths(to.shape);
  for (std::size_t i = 0; i < from.shape.size() && s_a[i] < path.start_m; ++i)
    path.on_from.push_back(lane_point(from.shape[i], from));
  const int n = std::max(kMinSamples, static_cast<int>(std::ceil(change / kSampleSpacingM)));
  const double speed = std::min(from.speed_limit, to.speed_limit);
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    const double x = path.start_m + t * change;
    const Point a = point_along(from.shape, x), b = point_along(to.shape, x * to_scale);
    const double w = smoothstep5(t), gap = std::hypot(b.x - a.x, b.y - a.y);
    const double towards = (1.0 - w) * gap + to.half_width, away = w * gap + from.half_width;
    PathPoint p{a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), speed, {}};
    p.widths = to_left ? LaneWidths{towards, away} : LaneWidths{away, towards};
    if (k == n) p = lane_point({p.x, p.y}, to);  // from here on lane B alone
    if (2 * k <= n) path.on_from.push_back(p);
    if (2 * k >= n) path.on_to.push_back(p);
  }
  for (std::size_t i = 0; i < to.shape.size(); ++i)
    if (s_b[i] > path.end_m * to_scale + 1e-6) path.on_to.push_back(lane_point(to.shape[i], to));
  return path;
}

}  // namespace advroad::sumo
