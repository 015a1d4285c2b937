#pragma once
// Exact first and second derivatives of small templated functions with Eigen's
// forward-mode AutoDiffScalar, fixed-size derivative vectors (no heap allocation).
//
// Second order is forward-over-forward: the outer AutoDiffScalar's value and
// derivatives are themselves first-order AutoDiffScalars. Nested AutoDiffScalar does
// not mix with Eigen expressions of double and AutoDiff matrices, so the functions
// differentiated here are written with scalar arithmetic only.
//
// A differentiated function is any callable `f(const std::array<T, NV>&)` returning
// T (scalar) or std::array<T, NY> (vector), generic in T.
#include <Eigen/Core>
#include <array>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>

namespace advroad::mpc {

template <int NV>
using Gradient = Eigen::Matrix<double, NV, 1>;
template <int NV>
using HessianMatrix = Eigen::Matrix<double, NV, NV>;
template <int NV>
using AdFirst = Eigen::AutoDiffScalar<Gradient<NV>>;
template <int NV>
using AdSecond = Eigen::AutoDiffScalar<Eigen::Matrix<AdFirst<NV>, NV, 1>>;

// The scalar type of the array a generic lambda receives. Lambdas that combine AutoDiff
// values must return this type, not `auto`: Eigen's AutoDiff operators return
// expression templates that would reference the lambda's locals after it returns.
template <typename Array>
using ScalarOf = typename std::decay_t<Array>::value_type;

template <int NV>
std::array<AdFirst<NV>, NV> seed_first_order(const std::array<double, NV>& at) {
  std::array<AdFirst<NV>, NV> x;
  for (int i = 0; i < NV; ++i) x[i] = AdFirst<NV>(at[i], NV, i);
  return x;
}

template <int NV>
std::array<AdSecond<NV>, NV> seed_second_order(const std::array<double, NV>& at) {
  std::array<AdSecond<NV>, NV> x;
  for (int i = 0; i < NV; ++i) {
    x[i].value() = AdFirst<NV>(at[i], NV, i);
    for (int j = 0; j < NV; ++j) x[i].derivatives()(j) = AdFirst<NV>(i == j ? 1.0 : 0.0, Gradient<NV>::Zero());
  }
  return x;
}

// The drivers below are flattened: everything the differentiated function calls (the
// AutoDiffScalar operators, the model's templated functions) is inlined into them.
// AutoDiff is only cheap once its expression templates are inlined, and GCC's inliner
// stops at its growth limits in translation units with many instantiations, leaving
// small operators out of line (measured with callgrind on bench_mpc at N = 40: the
// trapezoid Hessian 356 -> 167 M instructions, eval_h 489 -> 210 M). Inlining does not
// change the arithmetic (no fast-math, no contraction), so the values are bit-identical.

// Value and gradient of a scalar function.
template <int NV, typename F>
[[gnu::flatten]] double value_and_gradient(const F& f, const std::array<double, NV>& at, Gradient<NV>& gradient) {
  const AdFirst<NV> y = f(seed_first_order<NV>(at));
  gradient = y.derivatives();
  return y.value();
}

// Values and Jacobian (NY x NV) of a vector function.
template <int NV, int NY, typename F>
[[gnu::flatten]] void value_and_jacobian(const F& f, const std::array<double, NV>& at,
                                         std::array<double, NY>& value, Eigen::Matrix<double, NY, NV>& jacobian) {
  const std::array<AdFirst<NV>, NY> y = f(seed_first_order<NV>(at));
  for (int r = 0; r < NY; ++r) {
    value[r] = y[r].value();
    jacobian.row(r) = y[r].derivatives().transpose();
  }
}

// Full (symmetric) Hessian of a scalar function.
template <int NV, typename F>
[[gnu::flatten]] void hessian(const F& f, const std::array<double, NV>& at, HessianMatrix<NV>& result) {
  const AdSecond<NV> y = f(seed_second_order<NV>(at));
  for (int i = 0; i < NV; ++i)
    for (int j = 0; j < NV; ++j) result(i, j) = y.derivatives()(i).derivatives()(j);
}

}  // namespace advroad::mpc
