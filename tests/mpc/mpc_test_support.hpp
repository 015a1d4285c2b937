#pragma once
// Small roads and a kinematic plant for the MPC tests and benchmark (independent of
// the project's Road class).
#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "model/curvilinear.hpp"
#include "road/road_view.hpp"

namespace advroad::mpc_test {

// Piecewise-constant curvature segments joined by C2 blends (quintic smoothstep over
// `blend` metres centred on each joint); optional speed-limit zones.
class SegmentRoad : public RoadView {
 public:
  struct Segment {
    double length;
    double kappa;
  };
  struct SpeedZone {
    double s_begin;
    double limit;
  };

  SegmentRoad(std::vector<Segment> segments, double blend, double speed_limit, LaneWidths lane = {1.75, 1.75})
      : segments_(std::move(segments)), blend_(blend), lane_(lane) {
    zones_.push_back({-1e18, speed_limit});
    double s = 0;
    for (const auto& seg : segments_) {
      starts_.push_back(s);
      s += seg.length;
    }
    length_ = s;
  }

  void add_speed_zone(double s_begin, double limit) {
    zones_.push_back({s_begin, limit});
    std::sort(zones_.begin(), zones_.end(), [](const SpeedZone& a, const SpeedZone& b) { return a.s_begin < b.s_begin; });
  }

  double length() const override { return length_; }

  CurvatureSample curvature(double s) const override {
    const std::size_t n = segments_.size();
    // Joint j (between segment j-1 and j) at starts_[j].
    for (std::size_t j = 1; j < n; ++j) {
      const double t = (s - (starts_[j] - blend_ / 2)) / blend_;
      if (t > 0 && t < 1) {
        const double jump = segments_[j].kappa - segments_[j - 1].kappa;
        const double p = t * t * t * (10 - 15 * t + 6 * t * t);
        const double dp = 30 * t * t * (1 - t) * (1 - t);
        const double ddp = 60 * t * (1 - t) * (1 - 2 * t);
        return {segments_[j - 1].kappa + jump * p, jump * dp / blend_, jump * ddp / (blend_ * blend_)};
      }
    }
    return {segments_[segment_at(s)].kappa, 0.0, 0.0};
  }

  double speed_limit(double s) const override {
    double limit = zones_.front().limit;
    for (const auto& z : zones_)
      if (s >= z.s_begin) limit = z.limit;
    return limit;
  }

  LaneWidths widths(double) const override { return lane_; }

  // Exact: the blends are monotone, so the maximum is at an end or on a plateau.
  double max_abs_curvature(double s0, double s1) const override {
    s0 = std::clamp(s0, 0.0, length_);
    s1 = std::clamp(s1, 0.0, length_);
    double best = std::max(std::abs(curvature(s0).kappa), std::abs(curvature(s1).kappa));
    for (std::size_t i = 0; i < segments_.size(); ++i) {
      const double a = starts_[i] + (i > 0 ? blend_ / 2 : -1e18);
      const double b = starts_[i] + segments_[i].length - (i + 1 < segments_.size() ? blend_ / 2 : -1e18);
      if (a <= s1 && b >= s0) best = std::max(best, std::abs(segments_[i].kappa));
    }
    return best;
  }

 private:
  std::size_t segment_at(double s) const {
    std::size_t i = 0;
    while (i + 1 < segments_.size() && s >= starts_[i + 1]) ++i;
    return i;
  }

  std::vector<Segment> segments_;
  std::vector<double> starts_;
  std::vector<SpeedZone> zones_;
  double blend_;
  double length_ = 0;
  LaneWidths lane_;
};

// Smooth analytic curvature for derivative tests.
class SineRoad : public RoadView {
 public:
  double length() const override { return 1e6; }
  CurvatureSample curvature(double s) const override {
    return {0.01 + 0.02 * std::sin(0.1 * s), 0.002 * std::cos(0.1 * s), -0.0002 * std::sin(0.1 * s)};
  }
  double speed_limit(double) const override { return 20.0; }
  LaneWidths widths(double) const override { return {1.6, 1.9}; }
  double max_abs_curvature(double, double) const override { return 0.03; }
};

// The kinematic model as the plant: RK4 with `substeps` sub-steps per period.
inline PathState<double> kinematic_plant(const PathState<double>& x, const Input<double>& u, const RoadView& road,
                                         double wheelbase, double ts, int substeps = 10) {
  const double h = ts / substeps;
  auto rate = [&](const PathState<double>& y) { return path_rate(y, u, road.curvature(y.s).kappa, wheelbase); };
  auto add = [](const PathState<double>& y, const PathState<double>& r, double c) {
    return PathState<double>{y.s + c * r.s, y.d + c * r.d, y.mu + c * r.mu, y.v + c * r.v};
  };
  PathState<double> y = x;
  for (int i = 0; i < substeps; ++i) {
    const auto k1 = rate(y);
    const auto k2 = rate(add(y, k1, h / 2));
    const auto k3 = rate(add(y, k2, h / 2));
    const auto k4 = rate(add(y, k3, h));
    y = {y.s + h / 6 * (k1.s + 2 * k2.s + 2 * k3.s + k4.s), y.d + h / 6 * (k1.d + 2 * k2.d + 2 * k3.d + k4.d),
         y.mu + h / 6 * (k1.mu + 2 * k2.mu + 2 * k3.mu + k4.mu), y.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
    y.v = std::max(0.0, y.v);
  }
  return y;
}

// A straight of `straight` metres, a bend of radius `radius` turning `angle` rad, then
// another straight.
inline SegmentRoad straight_then_bend(double straight, double radius, double angle, double after, double speed_limit) {
  return SegmentRoad({{straight, 0.0}, {radius * angle, 1.0 / radius}, {after, 0.0}}, 10.0, speed_limit);
}

}  // namespace advroad::mpc_test
