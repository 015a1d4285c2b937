#include "road/curvature_spline.hpp"

#include <algorithm>
#include <cmath>

#include "road/uniform_bspline.hpp"

namespace advroad {
namespace {

constexpr auto kCubicBasis = bspline::blending_matrix<3>();

double cubic_value(const std::array<double, 4>& c, double u) { return ((c[3] * u + c[2]) * u + c[1]) * u + c[0]; }

}  // namespace

CurvatureSpline::CurvatureSpline(double s_begin, double knot_spacing) : s_begin_(s_begin), spacing_(knot_spacing) {}

void CurvatureSpline::rebuild(int first_interval) {
  const int count = static_cast<int>(coefficients_.size()) - 3;
  polys_.resize(static_cast<std::size_t>(count));
  interval_max_.resize(static_cast<std::size_t>(count));
  first_interval = std::max(0, first_interval);
  for (int k = first_interval; k < count; ++k) {
    Cubic& poly = polys_[static_cast<std::size_t>(k)];
    double inverse_power = 1.0;
    for (int m = 0; m < 4; ++m) {
      double coefficient = 0.0;
      for (int j = 0; j < 4; ++j) coefficient += kCubicBasis[j][m] * coefficients_[static_cast<std::size_t>(k + j)];
      poly[m] = coefficient * inverse_power;
      inverse_power /= spacing_;
    }
    interval_max_[static_cast<std::size_t>(k)] = max_abs_in(k, 0.0, spacing_);
  }
  const int blocks = (count + kBlock - 1) / kBlock;
  block_max_.resize(static_cast<std::size_t>(blocks));
  for (int b = first_interval / kBlock; b < blocks; ++b) {
    const auto first = interval_max_.begin() + b * kBlock;
    const auto last = interval_max_.begin() + std::min(count, (b + 1) * kBlock);
    block_max_[static_cast<std::size_t>(b)] = *std::max_element(first, last);
  }
}

void CurvatureSpline::set_domain(double s_first, double s_last) {
  s_first_ = s_first;
  s_last_ = s_last;
}

void CurvatureSpline::drop_front(int intervals) {
  intervals = std::clamp(intervals, 0, interval_count() - 1);
  if (intervals == 0) return;
  coefficients_.erase(coefficients_.begin(), coefficients_.begin() + intervals);
  polys_.erase(polys_.begin(), polys_.begin() + intervals);
  interval_max_.erase(interval_max_.begin(), interval_max_.begin() + intervals);
  s_begin_ += intervals * spacing_;
  // Blocks are aligned to interval indices, which just shifted: rebuild them all.
  const int count = interval_count();
  block_max_.assign(static_cast<std::size_t>((count + kBlock - 1) / kBlock), 0.0);
  for (int k = 0; k < count; ++k) {
    double& block = block_max_[static_cast<std::size_t>(k / kBlock)];
    block = std::max(block, interval_max_[static_cast<std::size_t>(k)]);
  }
}

int CurvatureSpline::interval_of(double s) const {
  const double position = (s - s_begin_) / spacing_;
  if (!(position > 0.0)) return 0;  // also NaN, which then propagates through u
  return std::min(static_cast<int>(position), interval_count() - 1);
}

CurvatureSample CurvatureSpline::evaluate_in(int interval, double u) const {
  const Cubic& c = polys_[static_cast<std::size_t>(interval)];
  return {cubic_value(c, u), (3.0 * c[3] * u + 2.0 * c[2]) * u + c[1], 6.0 * c[3] * u + 2.0 * c[2]};
}

CurvatureSample CurvatureSpline::at(double s) const {
  if (s < s_first_ || s > s_last_) {
    // Held constant beyond the ends.
    const double end = s < s_first_ ? s_first_ : s_last_;
    const int k = interval_of(end);
    return {evaluate_in(k, end - (s_begin_ + k * spacing_)).kappa, 0.0, 0.0};
  }
  const int k = interval_of(s);
  return evaluate_in(k, s - (s_begin_ + k * spacing_));
}

// max |cubic| on [u0, u1]: the ends and the stationary points inside.
double CurvatureSpline::max_abs_in(int interval, double u0, double u1) const {
  const Cubic& c = polys_[static_cast<std::size_t>(interval)];
  double best = std::max(std::abs(cubic_value(c, u0)), std::abs(cubic_value(c, u1)));
  const auto consider = [&](double u) {
    if (u > u0 && u < u1) best = std::max(best, std::abs(cubic_value(c, u)));
  };
  // Roots of 3 c3 u^2 + 2 c2 u + c1, in the cancellation-free form. The roots do
  // not depend on the scale of the coefficients: scaled by a power of two (exact,
  // so the roots are bit for bit the unscaled ones), b^2 - 4ad cannot underflow
  // on a (nearly) straight road, whose coefficients may be as small as 1e-300.
  double a = 3.0 * c[3], b = 2.0 * c[2], d = c[1];
  const double largest = std::max({std::abs(a), std::abs(b), std::abs(d)});
  if (!(largest > 0.0 && std::isfinite(largest))) return best;  // constant (or not a number)
  const int exponent = std::ilogb(largest);
  a = std::ldexp(a, -exponent);
  b = std::ldexp(b, -exponent);
  d = std::ldexp(d, -exponent);
  if (a == 0.0) {
    if (b != 0.0) consider(-d / b);
    return best;
  }
  const double discriminant = b * b - 4.0 * a * d;
  if (discriminant < 0.0) return best;
  const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
  consider(q / a);
  if (q != 0.0) consider(d / q);
  return best;
}

double CurvatureSpline::max_abs_of_intervals(int first, int last_exclusive) const {
  double best = 0.0;
  int k = first;
  for (; k < last_exclusive && k % kBlock != 0; ++k) best = std::max(best, interval_max_[static_cast<std::size_t>(k)]);
  for (; k + kBlock <= last_exclusive; k += kBlock) best = std::max(best, block_max_[static_cast<std::size_t>(k / kBlock)]);
  for (; k < last_exclusive; ++k) best = std::max(best, interval_max_[static_cast<std::size_t>(k)]);
  return best;
}

double CurvatureSpline::max_abs(double s0, double s1) const {
  if (s1 < s0) std::swap(s0, s1);
  s0 = std::clamp(s0, s_first_, s_last_);
  s1 = std::clamp(s1, s_first_, s_last_);
  const int k0 = interval_of(s0);
  const int k1 = interval_of(s1);
  const double u0 = s0 - (s_begin_ + k0 * spacing_);
  const double u1 = s1 - (s_begin_ + k1 * spacing_);
  if (k0 == k1) return max_abs_in(k0, u0, u1);
  const double ends = std::max(max_abs_in(k0, u0, spacing_), max_abs_in(k1, 0.0, u1));
  return std::max(ends, max_abs_of_intervals(k0 + 1, k1));
}

}  // namespace advroad
