#pragma once
// The road's centreline r(s) = (x(s), y(s)): a penalised smoothing spline.
//
// Why this fit: x(s) and y(s) are quintic B-splines on a uniform knot grid in s,
// fitted by least squares to the resampled polyline plus
//   lambda3 * integral |r'''|^2 ds  (+ a tiny lambda2 * integral |r''|^2 ds),
// with lambda3 = smoothing_length^6. Two properties decide it:
//  - It is linear in the control points (one sparse, banded SPD solve) and
//    anchored to the points everywhere, so there is no heading-integration drift
//    over kilometres.
//  - r''' is (nearly) the derivative of curvature, so a circle is almost free:
//    the penalty shrinks a circle of radius R only by a factor lambda3 / R^6
//    (6e-5 for R = 15 m, smoothing 3 m), which keeps the peak curvature of real
//    bends, while a corner is rounded over about smoothing_length. Penalising r''
//    instead would shrink every bend by ~lambda2 / R^4. (A penalty on the fourth
//    derivative was tried: no better noise/joint trade-off, wilder free ends.)
// Quintic (C4) makes the geometric curvature cross(r', r'') / |r'|^2 C2, so the
// curvature spline sampled from it is smooth, and it reproduces circles closely.
// The lambda2 ridge only makes the system definite when data are scarce (two
// points): it leaves straight lines free.
#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "road/polyline_samples.hpp"

namespace advroad {

// Position and its first three derivatives with respect to s.
struct CurvePoint {
  Eigen::Vector2d r{};
  Eigen::Vector2d dr{};
  Eigen::Vector2d ddr{};
  Eigen::Vector2d dddr{};
};

class CentrelineSpline {
 public:
  static constexpr int kDegree = 5;

  CentrelineSpline() = default;
  CentrelineSpline(double s_begin, double knot_spacing, double smoothing_length);

  // Grows the knot grid so that it covers [begin(), s_end]; never shrinks.
  void cover(double s_end);

  // Least-squares fit of the control points with index >= first_free, the others
  // held (so the curve before knot(first_free - kDegree) is untouched). `samples`
  // must be sorted by s; only those the free control points see are used.
  // Throws InputError if the result is not finite.
  void fit(std::span<const FitSample> samples, int first_free);

  // Removes the first `intervals` intervals; positions at larger s are unchanged.
  void drop_front(int intervals);

  // r and derivatives at s. Outside the grid the end polynomials are continued,
  // which the curvature sampling uses for its two knots beyond each end.
  CurvePoint evaluate(double s) const;
  // d heading / ds = cross(r', r'') / |r'|^2 at grid knot k (any integer k).
  double turn_rate_at_knot(int k) const;

  double begin() const { return s_begin_; }
  double spacing() const { return spacing_; }
  double knot(int k) const { return s_begin_ + k * spacing_; }
  int interval_count() const { return static_cast<int>(polys_.size()); }
  int control_count() const { return static_cast<int>(controls_.size()); }

 private:
  using Poly = std::array<Eigen::Vector2d, kDegree + 1>;  // coefficients of u^m, u = s - knot(k)
  void rebuild_polys(int first_interval);
  CurvePoint evaluate_in(int interval, double u) const;

  double s_begin_ = 0.0;
  double spacing_ = 1.0;
  double lambda3_ = 0.0;
  double lambda2_ = 0.0;
  std::vector<Eigen::Vector2d> controls_;
  std::vector<Poly> polys_;
};

}  // namespace advroad
