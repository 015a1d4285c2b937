#include "road/band_smoother.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "model/error.hpp"
#include "road/area_room.hpp"
#include "road/plane.hpp"

namespace advroad {
namespace {

struct Vertex {
  Eigen::Vector2d p;
  PathPoint attributes;
  std::size_t source;
};

struct Sample {
  Eigen::Vector2d c;
  Eigen::Vector2d normal;
  double s;
  std::size_t vertex;  // index into the vertices: the segment's start
  bool is_vertex;
};

// [1/m^3] pull of a sample to its centre point, per metre: small against the
// curvature term (which is ~ kappa^2), it only fixes where along a straight the
// samples sit.
constexpr double kAnchor = 1e-6;
// [1/m^3] pull of a sample along the centre line: about a tenth of what the
// curvature term charges one sample for sliding, so samples may even out their
// spacing round a kink but stay near where their offset is measured.
constexpr double kSlide = 1.0;

void require_positive(double value, const char* name) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << "band option " << name << " must be positive and finite, got " << value;
  throw InputError(message.str());
}

void require_non_negative(double value, const char* name) {
  if (std::isfinite(value) && value >= 0.0) return;
  std::ostringstream message;
  message << "band option " << name << " must be finite and at least 0, got " << value;
  throw InputError(message.str());
}

// Distinct vertices; a duplicate's attributes win, as Road::append does it.
std::vector<Vertex> distinct_vertices(std::span<const PathPoint> centre, double duplicate_distance) {
  std::vector<Vertex> vertices;
  for (std::size_t i = 0; i < centre.size(); ++i) {
    const Eigen::Vector2d p(centre[i].x, centre[i].y);
    if (!vertices.empty() && (p - vertices.back().p).norm() <= duplicate_distance) {
      vertices.back().attributes = centre[i];
      vertices.back().source = i;
      continue;
    }
    vertices.push_back({p, centre[i], i});
  }
  return vertices;
}

double turn_at(const std::vector<Vertex>& v, std::size_t k) {
  const Eigen::Vector2d a = v[k].p - v[k - 1].p, b = v[k + 1].p - v[k].p;
  return std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)));
}

std::vector<Sample> resample(const std::vector<Vertex>& v, double spacing) {
  std::vector<Sample> samples;
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const Eigen::Vector2d chord = v[k + 1].p - v[k].p;
    const double length = chord.norm();
    const Eigen::Vector2d normal = left_normal(chord / length);
    Eigen::Vector2d vertex_normal = normal;
    if (k > 0) {
      const Eigen::Vector2d before = left_normal((v[k].p - v[k - 1].p).normalized());
      if ((before + normal).norm() > 1e-6) vertex_normal = (before + normal).normalized();
    }
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
    for (int j = 0; j < pieces; ++j) {
      const double f = static_cast<double>(j) / pieces;
      samples.push_back({v[k].p + f * chord, j == 0 ? vertex_normal : normal, s + f * length, k, j == 0});
    }
    s += length;
  }
  const Eigen::Vector2d last_normal = left_normal((v.back().p - v[v.size() - 2].p).normalized());
  samples.push_back({v.back().p, last_normal, s, v.size() - 1, true});
  return samples;
}

// Energy 1/2 x^T H x of the curvature sum (see the header) in the stacked sample
// positions x = (p_0x, p_0y, p_1x, ...), plus a pull to the centre samples:
// `slide` along the centre line (the sum alone lets samples slide along the path,
// so that their offsets would no longer be measured where they were taken) and a
// weak `anchor` across it. q is the pull's linear term.
void curvature_energy(const std::vector<Sample>& samples, double anchor, double slide, Eigen::SparseMatrix<double>& hessian,
                      Eigen::VectorXd& q) {
  const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
  std::vector<Eigen::Triplet<double>> triplets;
  q = Eigen::VectorXd::Zero(2 * n);
  for (Eigen::Index i = 1; i + 1 < n; ++i) {
    const double behind = samples[i].s - samples[i - 1].s, ahead = samples[i + 1].s - samples[i].s;
    const double total = behind + ahead;
    const double weight = total;  // 2 * (h- + h+) / 2 of the 1/2 x^T H x form
    const std::array<double, 3> coef{2.0 / (behind * total), -2.0 / (behind * ahead), 2.0 / (ahead * total)};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int axis = 0; axis < 2; ++axis)
          triplets.emplace_back(2 * (i - 1 + a) + axis, 2 * (i - 1 + b) + axis, weight * coef[a] * coef[b]);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d tangent(samples[i].normal.y(), -samples[i].normal.x());
    const Eigen::Matrix2d pull = anchor * Eigen::Matrix2d::Identity() + slide * tangent * tangent.transpose();
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) triplets.emplace_back(2 * i + a, 2 * i + b, pull(a, b));
    q.segment<2>(2 * i) = -pull * samples[i].c;
  }
  hessian.resize(2 * n, 2 * n);
  hessian.setFromTriplets(triplets.begin(), triplets.end());
}

// Minimises 1/2 x^T H x + q^T x subject to lower_i <= n_i . (p_i - c_i) <= upper_i, and
// p_i = c_i where both are 0 (a stiff pin, 1e8 times H's largest diagonal).
// ADMM as OSQP runs it (Stellato et al. 2020): one sparse LDLT of
// H + sigma I + rho A^T A, then each iteration a back-substitution and a
// projection onto the band; A has one row n_i^T per free sample, so A^T A keeps
// H's 2x2 blocks. Stops when the band and stationarity residuals are below
// 1e-7 m and 1e-7 (scaled), or after 20000 iterations.
Eigen::VectorXd solve_band(const std::vector<Sample>& samples, const Eigen::SparseMatrix<double>& hessian,
                           const Eigen::VectorXd& q, const std::vector<double>& lower, const std::vector<double>& upper) {
  const auto pinned_at = [&](std::size_t k) { return upper[k] <= 0.0 && lower[k] >= 0.0; };
  const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
  const double pin = 1e8 * hessian.diagonal().cwiseAbs().maxCoeff();
  constexpr double kSigma = 1e-6, kRho = 0.1, kRelax = 1.6;
  Eigen::SparseMatrix<double> system = hessian;
  Eigen::VectorXd linear = q;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Sample& sample = samples[static_cast<std::size_t>(i)];
    const bool pinned = pinned_at(static_cast<std::size_t>(i));
    for (int a = 0; a < 2; ++a) {
      system.coeffRef(2 * i + a, 2 * i + a) += kSigma + (pinned ? pin : 0.0);
      if (pinned) linear[2 * i + a] -= pin * sample.c[a];
      if (pinned) continue;
      for (int b = 0; b < 2; ++b) system.coeffRef(2 * i + a, 2 * i + b) += kRho * sample.normal[a] * sample.normal[b];
    }
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(system);
  if (ldlt.info() != Eigen::Success) throw InputError("band smoothing: the curvature system is not definite");

  // z_i = n_i . p_i - n_i . c_i (the offset), y_i its multiplier.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n), z = Eigen::VectorXd::Zero(n), y = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) x.segment<2>(2 * i) = samples[static_cast<std::size_t>(i)].c;
  Eigen::VectorXd rhs(2 * n);
  for (int iteration = 0; iteration < 20000; ++iteration) {
    rhs = kSigma * x - linear;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Sample& sample = samples[static_cast<std::size_t>(i)];
      if (pinned_at(static_cast<std::size_t>(i))) continue;
      rhs.segment<2>(2 * i) += (kRho * (z[i] + sample.normal.dot(sample.c)) - y[i]) * sample.normal;
    }
    const Eigen::VectorXd x_tilde = ldlt.solve(rhs);
    double band_residual = 0.0, change = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (pinned_at(k)) continue;
      const Sample& sample = samples[k];
      const double z_tilde = sample.normal.dot(x_tilde.segment<2>(2 * i) - sample.c);
      const double relaxed = kRelax * z_tilde + (1.0 - kRelax) * z[i];
      const double z_next = std::clamp(relaxed + y[i] / kRho, lower[k], upper[k]);
      y[i] += kRho * (relaxed - z_next);
      change = std::max(change, std::abs(z_next - z[i]));
      z[i] = z_next;
      band_residual = std::max(band_residual, std::abs(z_tilde - z[i]));
    }
    x = kRelax * x_tilde + (1.0 - kRelax) * x;
    if (band_residual < 1e-7 && change < 1e-7) break;
  }
  return x;
}

}  // namespace

void BandOptions::validate() const {
  require_non_negative(e_max, "e_max");
  require_non_negative(car_width, "car_width");
  require_positive(coarse_turn, "coarse_turn");
  require_positive(window, "window");
  require_positive(spacing, "spacing");
  require_positive(duplicate_distance, "duplicate_distance");
  require_non_negative(area_margin, "area_margin");
  for (const BandArea& area : areas)
    if (!(std::isfinite(area.e_max) && area.e_max >= 0.0) || area.polygon.size() < 3) {
      std::ostringstream message;
      message << "band area needs an outline of 3 points or more and e_max finite and at least 0, got "
              << area.polygon.size() << " points, e_max " << area.e_max;
      throw InputError(message.str());
    }
  for (const int index : area_of)
    if (index < -1 || index >= static_cast<int>(areas.size())) {
      std::ostringstream message;
      message << "band option area_of names area " << index << " of " << areas.size();
      throw InputError(message.str());
    }
}

BandPath smooth_in_band(std::span<const PathPoint> centre, const BandOptions& options) {
  options.validate();
  if (!options.area_of.empty() && options.area_of.size() != centre.size()) {
    std::ostringstream message;
    message << "band option area_of has " << options.area_of.size() << " entries for " << centre.size() << " points";
    throw InputError(message.str());
  }
  BandPath unchanged{std::vector<PathPoint>(centre.begin(), centre.end()), std::vector<double>(centre.size(), 0.0),
                     std::vector<int>(centre.size(), -1), {}, false};
  for (std::size_t i = 0; i < centre.size(); ++i) unchanged.sources.push_back(i);
  const auto area_at = [&](std::size_t source) { return options.area_of.empty() ? -1 : options.area_of[source]; };
  const std::vector<Vertex> vertices = distinct_vertices(centre, options.duplicate_distance);
  const bool any_area = std::any_of(options.area_of.begin(), options.area_of.end(), [](int a) { return a >= 0; });
  if (vertices.size() < 3 || (options.e_max <= 0.0 && !any_area)) return unchanged;

  const std::vector<Sample> samples = resample(vertices, options.spacing);
  std::vector<double> kinks;  // s of the coarse vertices
  for (const Sample& sample : samples)
    if (sample.is_vertex && sample.vertex > 0 && sample.vertex + 1 < vertices.size() &&
        turn_at(vertices, sample.vertex) > options.coarse_turn)
      kinks.push_back(sample.s);
  // An area's samples count as kinks too: the lanes into and out of it get the lane
  // rule's band within the window, so that the reference may swing out before the
  // junction and in after it, as a driver does for a tight turn.
  if (any_area)
    for (const Sample& sample : samples)
      if (area_at(vertices[sample.vertex].source) >= 0) kinks.push_back(sample.s);
  std::sort(kinks.begin(), kinks.end());
  if (options.e_max <= 0.0) kinks.clear();
  if (kinks.empty() && !any_area) return unchanged;

  std::vector<double> lower(samples.size(), 0.0), upper(samples.size(), 0.0);
  std::vector<int> area_of_sample(samples.size(), -1);
  const double clearance = options.car_width / 2.0 + options.area_margin;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& sample = samples[i];
    const auto near = std::lower_bound(kinks.begin(), kinks.end(), sample.s - options.window);
    const LaneWidths& w = vertices[sample.vertex].attributes.widths;
    if (near != kinks.end() && *near <= sample.s + options.window) {
      upper[i] = std::clamp((w.left + w.right - options.car_width) / 4.0, 0.0, options.e_max);
      lower[i] = -upper[i];
    }
    // The last sample is the last vertex: it starts no segment.
    const int area = i + 1 < samples.size() ? area_at(vertices[sample.vertex].source) : -1;
    area_of_sample[i] = area;
    if (area < 0) continue;
    const BandArea& drivable = options.areas[static_cast<std::size_t>(area)];
    upper[i] = std::max(upper[i], room_along(drivable.polygon, sample.c, sample.normal, clearance, drivable.e_max));
    lower[i] = std::min(lower[i], -room_along(drivable.polygon, sample.c, -sample.normal, clearance, drivable.e_max));
  }

  Eigen::SparseMatrix<double> hessian;
  Eigen::VectorXd q;
  curvature_energy(samples, kAnchor, kSlide, hessian, q);
  const Eigen::VectorXd x = solve_band(samples, hessian, q, lower, upper);

  BandPath path;
  path.smoothed = true;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& sample = samples[i];
    const Vertex& vertex = vertices[sample.vertex];
    // Outside the windows the samples are the centre line's, exactly.
    const bool free = upper[i] > 0.0 || lower[i] < 0.0;
    Eigen::Vector2d p = free ? Eigen::Vector2d(x.segment<2>(2 * static_cast<Eigen::Index>(i))) : sample.c;
    // The band holds to the pin's precision; clamp so that it holds exactly.
    const double across = sample.normal.dot(p - sample.c);
    const double offset = std::clamp(across, lower[i], upper[i]);
    p += (offset - across) * sample.normal;
    PathPoint point = vertex.attributes;
    point.x = p.x();
    point.y = p.y();
    point.widths.left = vertex.attributes.widths.left - offset;
    point.widths.right = vertex.attributes.widths.right + offset;
    if (const int area = area_of_sample[i]; area >= 0) {
      const std::vector<Eigen::Vector2d>& polygon = options.areas[static_cast<std::size_t>(area)].polygon;
      point.widths.left = std::max(point.widths.left, reach_along(polygon, p, sample.normal));
      point.widths.right = std::max(point.widths.right, reach_along(polygon, p, -sample.normal));
    }
    path.points.push_back(point);
    path.offsets.push_back(offset);
    path.areas.push_back(area_of_sample[i]);
    path.sources.push_back(vertex.source);
  }
  return path;
}

}  // namespace advroad
