#include "road/area_room.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace advroad {

bool inside_polygon(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double distance_to_outline(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d edge = polygon[i] - polygon[j];
    const double length2 = edge.squaredNorm();
    const double f = length2 > 0.0 ? std::clamp((p - polygon[j]).dot(edge) / length2, 0.0, 1.0) : 0.0;
    best = std::min(best, (polygon[j] + f * edge - p).norm());
  }
  return best;
}

double room_along(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& c, const Eigen::Vector2d& d,
                  double clearance, double cap, double step) {
  if (polygon.size() < 3) return 0.0;
  const auto fits = [&](double u) {
    const Eigen::Vector2d p = c + u * d;
    return inside_polygon(polygon, p) && distance_to_outline(polygon, p) >= clearance;
  };
  if (!fits(0.0)) return 0.0;
  double room = 0.0;
  for (double u = step; u < cap; u += step) {
    if (!fits(u)) return room;
    room = u;
  }
  return fits(cap) ? cap : room;
}

double reach_along(std::span<const Eigen::Vector2d> polygon, const Eigen::Vector2d& p, const Eigen::Vector2d& d) {
  if (polygon.size() < 3 || !inside_polygon(polygon, p)) return 0.0;
  double nearest = std::numeric_limits<double>::infinity();
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    // p + t d = a + f (b - a), 0 <= f <= 1, t >= 0.
    const Eigen::Vector2d a = polygon[j], e = polygon[i] - polygon[j];
    const double det = d.x() * (-e.y()) - d.y() * (-e.x());
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector2d r = a - p;
    const double t = (r.x() * (-e.y()) - r.y() * (-e.x())) / det;
    const double f = (d.x() * r.y() - d.y() * r.x()) / det;
    if (t >= 0.0 && f >= 0.0 && f <= 1.0) nearest = std::min(nearest, t);
  }
  return std::isfinite(nearest) ? nearest : 0.0;
}

}  // namespace advroad
