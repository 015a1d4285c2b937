#pragma once
// Uniform B-splines in power form. On a uniform knot grid every interval sees the
// same Degree+1 blending polynomials b_j(t), t in [0, 1]: on interval k the spline
// is sum_j b_j(t) c_{k+j}. Writing them once as monomial coefficients lets the fit
// assemble its equations and the evaluators turn control points into per-interval
// polynomials (Horner at run time, no basis recursion).
#include <array>

namespace advroad::bspline {

// [j][m]: coefficient of t^m in b_j(t).
template <int Degree>
using Blending = std::array<std::array<double, Degree + 1>, Degree + 1>;

template <int Degree>
using Weights = std::array<double, Degree + 1>;

constexpr double binomial(int n, int k) {
  double result = 1.0;
  for (int i = 1; i <= k; ++i) result = result * (n - k + i) / i;
  return result;
}

constexpr double integer_power(double base, int exponent) {
  double result = 1.0;
  for (int i = 0; i < exponent; ++i) result *= base;
  return result;
}

// b_j(t) = N(t + Degree - j) with the cardinal B-spline
// N(x) = 1/Degree! sum_k (-1)^k C(Degree+1, k) (x - k)_+^Degree; on the interval
// only the terms with k <= Degree - j are switched on.
template <int Degree>
constexpr Blending<Degree> blending_matrix() {
  Blending<Degree> matrix{};
  double factorial = 1.0;
  for (int i = 2; i <= Degree; ++i) factorial *= i;
  for (int j = 0; j <= Degree; ++j) {
    for (int k = 0; k <= Degree - j; ++k) {
      const double shift = Degree - j - k;
      const double outer = (k % 2 == 0 ? 1.0 : -1.0) * binomial(Degree + 1, k) / factorial;
      for (int m = 0; m <= Degree; ++m) {
        matrix[j][m] += outer * binomial(Degree, m) * integer_power(shift, Degree - m);
      }
    }
  }
  return matrix;
}

// Coefficients of the order-th derivative of the polynomial given by `poly`.
template <int Degree>
constexpr std::array<double, Degree + 1> differentiate(std::array<double, Degree + 1> poly, int order) {
  for (int o = 0; o < order; ++o) {
    for (int m = 0; m < Degree; ++m) poly[m] = (m + 1) * poly[m + 1];
    poly[Degree] = 0.0;
  }
  return poly;
}

// G[a][b] = integral over t in [0, 1] of b_a^(order)(t) b_b^(order)(t): the
// roughness penalty of one interval in the interval's own variable t.
template <int Degree>
constexpr Blending<Degree> derivative_gram(int order) {
  const Blending<Degree> basis = blending_matrix<Degree>();
  Blending<Degree> gram{};
  for (int a = 0; a <= Degree; ++a) {
    const auto da = differentiate<Degree>(basis[a], order);
    for (int b = 0; b <= Degree; ++b) {
      const auto db = differentiate<Degree>(basis[b], order);
      double integral = 0.0;
      for (int m = 0; m <= Degree; ++m) {
        for (int n = 0; n <= Degree; ++n) integral += da[m] * db[n] / (m + n + 1);
      }
      gram[a][b] = integral;
    }
  }
  return gram;
}

// b_j(t) for all j.
template <int Degree>
constexpr Weights<Degree> blend_weights(const Blending<Degree>& basis, double t) {
  Weights<Degree> weights{};
  for (int j = 0; j <= Degree; ++j) {
    double value = 0.0;
    for (int m = Degree; m >= 0; --m) value = value * t + basis[j][m];
    weights[j] = value;
  }
  return weights;
}

}  // namespace advroad::bspline
