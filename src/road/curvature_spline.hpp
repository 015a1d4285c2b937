#pragma once
// kappa(s) as a uniform cubic B-spline: C2 by construction, O(1) evaluation (the
// interval follows from s by one division, then Horner on four coefficients), and
// an exact max |kappa| over any window from per-interval maxima of the cubic.
//
// The coefficients come from samples f_k of the geometry's turn rate at the knots
// by the local quasi-interpolant c = (-f_{k-1} + 8 f_k - f_{k+1}) / 6, which
// reproduces cubics (error O(h^4)) and needs no global solve, so growing the road
// changes kappa only next to the samples that changed.
#include <algorithm>
#include <array>
#include <vector>

#include "road/road_view.hpp"

namespace advroad {

class CurvatureSpline {
 public:
  CurvatureSpline() = default;
  CurvatureSpline(double s_begin, double knot_spacing);

  // Sets the number of intervals and recomputes every coefficient from index
  // first_coefficient on, where coefficient i is centred on knot i - 1 and
  // `turn_rate_at_knot(k)` gives f_k for any integer k (two knots beyond each end
  // are asked for). Intervals before first_coefficient - 3 are untouched.
  template <typename Sampler>
  void update(int interval_count, int first_coefficient, const Sampler& turn_rate_at_knot) {
    coefficients_.resize(static_cast<std::size_t>(interval_count + 3));
    for (int i = std::max(0, first_coefficient); i < interval_count + 3; ++i) {
      coefficients_[static_cast<std::size_t>(i)] =
          (-turn_rate_at_knot(i - 2) + 8.0 * turn_rate_at_knot(i - 1) - turn_rate_at_knot(i)) / 6.0;
    }
    rebuild(first_coefficient - 3);
  }

  // The s range over which kappa is the spline; outside it kappa is held at the
  // end value with zero derivatives. Must lie within the knot grid.
  void set_domain(double s_first, double s_last);

  // Removes the first `intervals` intervals; kappa at larger s is unchanged.
  void drop_front(int intervals);

  CurvatureSample at(double s) const;
  // Exact max |kappa| over [s0, s1] clamped to the domain (either order).
  double max_abs(double s0, double s1) const;

  double begin() const { return s_begin_; }
  double spacing() const { return spacing_; }
  int interval_count() const { return static_cast<int>(polys_.size()); }

 private:
  using Cubic = std::array<double, 4>;  // coefficients of u^m, u = s - knot(k)
  static constexpr int kBlock = 32;     // intervals per block of the range maximum

  void rebuild(int first_interval);
  int interval_of(double s) const;
  CurvatureSample evaluate_in(int interval, double u) const;
  double max_abs_in(int interval, double u0, double u1) const;
  double max_abs_of_intervals(int first, int last_exclusive) const;

  double s_begin_ = 0.0;
  double spacing_ = 1.0;
  double s_first_ = 0.0;
  double s_last_ = 0.0;
  std::vector<double> coefficients_;
  std::vector<Cubic> polys_;
  std::vector<double> interval_max_;  // max |kappa| over each whole interval
  std::vector<double> block_max_;     // max of interval_max_ over each block
};

}  // namespace advroad
