#include "road/polyline_samples.hpp"

#include <algorithm>
#include <cmath>

namespace advroad {

PolylineSamples::PolylineSamples(double spacing, double vertex_weight)
    : spacing_(spacing), vertex_weight_(vertex_weight) {}

double PolylineSamples::append_vertex(const Eigen::Vector2d& point) {
  if (samples_.empty()) {
    samples_.push_back({0.0, point, vertex_weight_, true});
    return 0.0;
  }
  const FitSample start = samples_.back();
  const Eigen::Vector2d chord = point - start.point;
  const double length = chord.norm();
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / spacing_)));
  const double step = length / pieces;
  // Each sample stands for half of each sub-segment next to it.
  samples_.back().weight += 0.5 * step;
  for (int i = 1; i < pieces; ++i) {
    const double fraction = static_cast<double>(i) / pieces;
    samples_.push_back({start.s + fraction * length, start.point + fraction * chord, step});
  }
  samples_.push_back({start.s + length, point, 0.5 * step + vertex_weight_, true});
  return samples_.back().s;
}

void PolylineSamples::drop_before(double s) {
  if (samples_.size() <= 1) return;
  const auto first_kept = std::lower_bound(samples_.begin(), samples_.end() - 1, s,
                                           [](const FitSample& sample, double value) { return sample.s < value; });
  samples_.erase(samples_.begin(), first_kept);
}

}  // namespace advroad
