#include "road/road.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "model/error.hpp"
#include "road/plane.hpp"

namespace advroad {
namespace {

// How far past either end the path continues (on the end arc) for projection.
constexpr double kExtrapolation = 20.0;
// Foot-point accuracy: the residual is a distance [m].
constexpr double kFootTolerance = 1e-12;
// Knot intervals a road may hold (1000 km at the default 0.5 m spacing). The fit's
// memory grows with them and knot indices are ints; a long drive stays far below
// it with trim_before().
constexpr double kMaxIntervals = 2e6;

void require_positive_option(double value, const char* name) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << "road option " << name << " must be positive and finite, got " << value;
  throw InputError(message.str());
}

}  // namespace

void RoadOptions::validate() const {
  require_positive_option(knot_spacing, "knot_spacing");
  require_positive_option(smoothing_length, "smoothing_length");
  require_positive_option(vertex_weight, "vertex_weight");
  require_positive_option(duplicate_distance, "duplicate_distance");
  require_positive_option(capture_distance, "capture_distance");
  require_positive_option(search_window, "search_window");
  require_positive_option(fidelity_tolerance, "fidelity_tolerance");
  if (!(std::isfinite(max_vertex_boost) && max_vertex_boost >= 1.0)) {
    std::ostringstream message;
    message << "road option max_vertex_boost must be at least 1, got " << max_vertex_boost;
    throw InputError(message.str());
  }
  if (!(std::isfinite(refit_length) && refit_length >= 10.0 * knot_spacing)) {
    std::ostringstream message;
    message << "road option refit_length must be at least 10 knot spacings (" << 10.0 * knot_spacing << " m), got "
            << refit_length;
    throw InputError(message.str());
  }
}

Road::Road(const RoadOptions& options)
    : options_(options),
      samples_(options.knot_spacing, options.vertex_weight),
      geometry_(0.0, options.knot_spacing, options.smoothing_length),
      kappa_(0.0, options.knot_spacing) {
  options_.validate();
}

Road Road::from_polyline(std::span<const PathPoint> points, const RoadOptions& options) {
  Road road(options);
  for (std::size_t i = 0; i < points.size(); ++i) validate_path_point(points[i], "polyline point " + std::to_string(i));
  road.check_extent(points, "polyline point ");
  for (const PathPoint& point : points) road.append(point);
  if (road.vertex_count_ < 2) {
    std::ostringstream message;
    message << "polyline needs at least two distinct points (points closer than " << options.duplicate_distance
            << " m count as one), got " << points.size() << " point(s), " << road.vertex_count_ << " distinct";
    throw InputError(message.str());
  }
  road.end_ = road.samples_.last_s();
  road.refit(0);
  return road;
}

Road Road::from_pieces(const Pose2& start, std::span<const RoadPiece> pieces, const PieceRoadOptions& options) {
  const auto points = sample_pieces(start, pieces, options.transition_length, options.sample_spacing);
  return from_polyline(points, options.fit);
}

// Walks the points as append() will (same origin, same duplicate rule, same
// arithmetic for s) and refuses them before anything changes if the road would
// grow beyond kMaxIntervals, or to a length that is not finite (coordinates far
// apart enough to overflow the distance).
void Road::check_extent(std::span<const PathPoint> points, const std::string& what) const {
  const bool fresh = vertex_count_ == 0;
  if (points.empty()) return;
  const Eigen::Vector2d origin = fresh ? Eigen::Vector2d(points[0].x, points[0].y) : origin_;
  Eigen::Vector2d last = fresh ? Eigen::Vector2d::Zero() : samples_.last_vertex();
  double s = fresh ? 0.0 : samples_.last_s();
  const double longest = kMaxIntervals * options_.knot_spacing;
  for (std::size_t i = fresh ? 1 : 0; i < points.size(); ++i) {
    const Eigen::Vector2d relative = Eigen::Vector2d(points[i].x, points[i].y) - origin;
    const double distance = (relative - last).norm();
    if (distance <= options_.duplicate_distance) continue;  // append() drops it
    s += distance;
    last = relative;
    if (std::isfinite(s) && s - start_ <= longest) continue;
    std::ostringstream message;
    message << what << i << ": the road would be " << s - start_ << " m long, more than the "
            << static_cast<long>(kMaxIntervals) << " knot intervals (" << longest << " m at knot_spacing "
            << options_.knot_spacing << " m) a road may hold";
    throw InputError(message.str());
  }
}

bool Road::append(const PathPoint& point) {
  if (vertex_count_ == 0) origin_ = {point.x, point.y};
  const Eigen::Vector2d relative = Eigen::Vector2d(point.x, point.y) - origin_;
  const bool duplicate =
      vertex_count_ > 0 && (relative - samples_.last_vertex()).norm() <= options_.duplicate_distance;
  const double s = duplicate ? samples_.last_s() : samples_.append_vertex(relative);
  // A duplicate still carries attributes: the first point of the next lane wins.
  speed_limits_.set_from(s, point.speed_limit);
  widths_.set_from(s, point.widths);
  if (!duplicate) ++vertex_count_;
  return !duplicate;
}

// The smoothing length is chosen for noise (SUMO rounds shapes to 1 cm) and for
// corners (rounded over a few metres, so kappa stays steerable). A real bend
// joint (straight into R = 15 m) is then missed by a few centimetres, so the fit
// is iteratively reweighted: a vertex missed by more than fidelity_tolerance has
// its weight raised by (miss / tolerance)^2, up to max_vertex_boost in total.
// Joints and sparse bends end up within 2 cm; a sharp corner, which no bounded
// curvature can follow, hits the cap and stays rounded. Boosts in the refitted
// part are recomputed from scratch, so growing the road matches a one-shot fit.
void Road::refit(int first_free_control) {
  geometry_.cover(end_);
  const double refit_from = geometry_.knot(std::max(0, first_free_control - CentrelineSpline::kDegree));
  for (auto sample = first_sample_at(refit_from); sample != samples_.samples().end(); ++sample) sample->boost = 1.0;
  geometry_.fit(samples_.samples(), first_free_control);
  constexpr int kMaxReweightPasses = 8;
  for (int pass = 0; pass < kMaxReweightPasses && boost_missed_vertices(refit_from); ++pass) {
    geometry_.fit(samples_.samples(), first_free_control);
  }
  // Controls >= F move geometry intervals >= F - degree, hence the turn-rate
  // samples there, hence the curvature coefficients >= F - degree.
  const int first_coefficient = std::max(0, first_free_control - CentrelineSpline::kDegree);
  kappa_.update(geometry_.interval_count(), first_coefficient,
                [this](int knot) { return geometry_.turn_rate_at_knot(knot); });
  kappa_.set_domain(start_, end_);
}

std::vector<FitSample>::iterator Road::first_sample_at(double s) {
  auto& samples = samples_.samples();
  return std::lower_bound(samples.begin(), samples.end(), s,
                          [](const FitSample& sample, double value) { return sample.s < value; });
}

bool Road::boost_missed_vertices(double from) {
  bool changed = false;
  for (auto it = first_sample_at(from); it != samples_.samples().end(); ++it) {
    FitSample& sample = *it;
    if (!sample.vertex || sample.boost >= options_.max_vertex_boost) continue;
    const CurvePoint c = geometry_.evaluate(sample.s);
    const Eigen::Vector2d miss_vector = sample.point - c.r;
    // Distance across the path: a slip along it is just a different foot point.
    const double miss = std::abs(miss_vector.dot(left_normal(c.dr.normalized())));
    if (miss <= options_.fidelity_tolerance) continue;
    const double ratio = miss / options_.fidelity_tolerance;
    sample.boost = std::min(options_.max_vertex_boost, sample.boost * ratio * ratio);
    changed = true;
  }
  return changed;
}

std::size_t Road::extend(std::span<const PathPoint> points) {
  // Validate everything first: a bad point must not leave a half-grown road.
  for (std::size_t i = 0; i < points.size(); ++i) validate_path_point(points[i], "extension point " + std::to_string(i));
  check_extent(points, "extension point ");
  const double old_end = end_;
  std::size_t appended = 0;
  for (const PathPoint& point : points) {
    if (append(point)) ++appended;
  }
  if (appended == 0) return 0;
  end_ = samples_.last_s();
  // Curvature interval k depends on controls up to k + 8 (quasi-interpolant:
  // 3 coefficients, each 2 turn-rate samples, each 5 controls), so freeing the
  // controls from here on leaves kappa before old_end - refit_length untouched.
  const double h = options_.knot_spacing;
  // (In double up to the clamp: a refit_length beyond the road must not overflow the int.)
  const double first_unchanged_interval = std::ceil((old_end - options_.refit_length - geometry_.begin()) / h);
  refit(static_cast<int>(std::max(0.0, first_unchanged_interval + 3 + CentrelineSpline::kDegree)));
  return appended;
}

void Road::trim_before(double s) {
  // Keep what a later extend() may refit, and the samples its turn rates need.
  const double h = options_.knot_spacing;
  const double keep_from = std::min(s, end_ - options_.refit_length - 20.0 * h);
  const double whole_intervals = std::floor((keep_from - geometry_.begin()) / h);
  if (!(whole_intervals >= 1.0)) return;  // also a NaN s
  const int intervals = static_cast<int>(std::min(whole_intervals, static_cast<double>(geometry_.interval_count())));
  geometry_.drop_front(intervals);
  kappa_.drop_front(intervals);
  start_ = geometry_.begin();
  kappa_.set_domain(start_, end_);
  samples_.drop_before(start_);
  speed_limits_.drop_before(start_);
  widths_.drop_before(start_);
}

Road::Frame Road::frame(double s) const {
  if (s >= start_ && s <= end_) {
    const CurvePoint p = geometry_.evaluate(s);
    const double speed = p.dr.norm();
    const double cross = p.dr.x() * p.ddr.y() - p.dr.y() * p.ddr.x();
    return {p.r, p.dr / speed, std::atan2(p.dr.y(), p.dr.x()), cross / (speed * speed), speed};
  }
  // Beyond an end: the arc of the end curvature, exact for kappa held constant.
  const double edge = s < start_ ? start_ : end_;
  Frame f = frame(edge);
  const double kappa = kappa_.at(edge).kappa;
  const double ds = s - edge;
  const double turn = kappa * ds;
  const bool small = std::abs(turn) < 1e-4;
  const double along = small ? ds * (1.0 - turn * turn / 6.0) : std::sin(turn) / kappa;
  const double across = small ? ds * turn * (0.5 - turn * turn / 24.0) : (1.0 - std::cos(turn)) / kappa;
  f.r += along * f.tangent + across * left_normal(f.tangent);
  f.heading = wrap_angle(f.heading + turn);
  f.tangent = {std::cos(f.heading), std::sin(f.heading)};
  f.turn_rate = kappa;
  f.speed = 1.0;
  return f;
}

Pose2 Road::pose(double s) const {
  const Frame f = frame(s);
  return {origin_.x() + f.r.x(), origin_.y() + f.r.y(), f.heading};
}

Pose2 Road::to_global(double s, double d, double mu) const {
  const Frame f = frame(s);
  const Eigen::Vector2d p = origin_ + f.r + d * left_normal(f.tangent);
  return {p.x(), p.y(), wrap_angle(f.heading + mu)};
}

// (p - r(s)) . t(s): positive while the foot lies ahead of s. The distance to p
// decreases along s exactly where this is positive (d/ds |p - r|^2 / 2 = -|r'| g).
double Road::foot_residual(const Eigen::Vector2d& p, double s) const {
  const Frame f = frame(s);
  return (p - f.r).dot(f.tangent);
}

// Root of the residual in [behind, ahead] with residual(behind) >= 0 >= residual(ahead):
// Newton, falling back to bisection whenever it would leave the bracket.
double Road::refine_foot(const Eigen::Vector2d& p, double behind, double ahead) const {
  double s = 0.5 * (behind + ahead);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Frame f = frame(s);
    const Eigen::Vector2d offset = p - f.r;
    const double residual = offset.dot(f.tangent);
    if (std::abs(residual) < kFootTolerance) break;
    (residual > 0.0 ? behind : ahead) = s;
    const double slope = -f.speed + offset.dot(left_normal(f.tangent)) * f.turn_rate;
    double next = slope < 0.0 ? s - residual / slope : 0.5 * (behind + ahead);
    if (!(next > behind && next < ahead)) next = 0.5 * (behind + ahead);
    if (std::abs(next - s) < 1e-14 * std::max(1.0, std::abs(s))) return next;
    s = next;
  }
  return s;
}

// The local minimum of the distance reached from s going downhill: Newton first
// (the hint is usually within centimetres), then a walk in steps of two knots to
// bracket the foot. `found` is false if the walk exceeded max_walk.
double Road::descend_to_foot(const Eigen::Vector2d& p, double s, double max_walk, bool& found) const {
  const double lowest = start_ - kExtrapolation;
  const double highest = end_ + kExtrapolation;
  const double step = 2.0 * options_.knot_spacing;
  found = true;
  double newton = s;
  for (int iteration = 0; iteration < 8; ++iteration) {
    const Frame f = frame(newton);
    const Eigen::Vector2d offset = p - f.r;
    const double residual = offset.dot(f.tangent);
    if (std::abs(residual) < kFootTolerance) return newton;
    const double slope = -f.speed + offset.dot(left_normal(f.tangent)) * f.turn_rate;
    const double change = -residual / slope;
    // Only a descent to a minimum (slope < 0) within one step is trusted.
    if (!(slope < 0.0) || std::abs(change) > step) break;
    newton = std::clamp(newton + change, lowest, highest);
  }

  double a = s;
  const double direction = foot_residual(p, a) >= 0.0 ? 1.0 : -1.0;
  for (double walked = 0.0; walked <= max_walk; walked += step) {
    const double b = std::clamp(a + direction * step, lowest, highest);
    if (b == a) return a;  // the foot lies beyond the extrapolated end
    const double residual_b = foot_residual(p, b);
    if (direction > 0.0 ? residual_b <= 0.0 : residual_b >= 0.0) {
      return direction > 0.0 ? refine_foot(p, a, b) : refine_foot(p, b, a);
    }
    a = b;
  }
  found = false;
  return a;
}

double Road::nearest_knot_s(const Eigen::Vector2d& p) const {
  double best_s = end_;
  double best = (p - frame(end_).r).squaredNorm();
  for (int k = 0; k < geometry_.interval_count() && geometry_.knot(k) <= end_; ++k) {
    const double distance = (p - geometry_.evaluate(geometry_.knot(k)).r).squaredNorm();
    if (distance < best) {
      best = distance;
      best_s = geometry_.knot(k);
    }
  }
  return best_s;
}

FrenetPose Road::project(double x, double y, double yaw, double s_hint) const {
  const Eigen::Vector2d p = Eigen::Vector2d(x, y) - origin_;
  const double hint = std::isfinite(s_hint) ? std::clamp(s_hint, start_ - kExtrapolation, end_ + kExtrapolation) : start_;
  const auto distance_at = [&](double s) { return (p - frame(s).r).norm(); };

  bool found = false;
  double s = descend_to_foot(p, hint, options_.search_window, found);
  if (!found || distance_at(s) > options_.capture_distance) {
    bool found_global = false;
    const double global = descend_to_foot(p, nearest_knot_s(p), options_.search_window, found_global);
    if (!found || distance_at(global) < distance_at(s)) s = global;
  }
  const Frame f = frame(s);
  return {s, (p - f.r).dot(left_normal(f.tangent)), wrap_angle(yaw - f.heading)};
}

}  // namespace advroad
