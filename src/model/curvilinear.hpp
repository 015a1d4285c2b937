#pragma once
// Curvilinear kinematic bicycle model (SPEC section 1), written once for any scalar
// type T (double for values, Eigen::AutoDiffScalar for exact derivatives).
//
// Written with scalar arithmetic on purpose: nested AutoDiffScalar does not combine
// with Eigen expressions that mix double and AutoDiff matrices, and the kernel
// algorithm relies on the exact order of floating-point operations below.
#include <cmath>

namespace advroad {

// Full path-following state x = (s, d, mu, v) and input u = (delta, a).
template <typename T>
struct PathState {
  T s, d, mu, v;
};

template <typename T>
struct Input {
  T delta, a;
};

// Reduced state of the safe-set game z = (d, mu, v); the road's curvature is the
// adversary's input.
template <typename T>
struct ReducedState {
  T d, mu, v;
};

// dx/dt of the full model, with kappa = kappa(s) supplied by the caller so that it
// may carry derivatives with respect to s.
template <typename T>
PathState<T> path_rate(const PathState<T>& x, const Input<T>& u, const T& kappa, double wheelbase) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T along = x.v * cos(x.mu) / (1.0 - x.d * kappa);
  return {along, x.v * sin(x.mu), x.v * tan(u.delta) / wheelbase - kappa * along, u.a};
}

// dz/dt of the reduced model. The expression order is part of the kernel contract:
// dmu = v tan(delta) / L - kappa * (v cos(mu) / (1 - d kappa)).
template <typename T>
ReducedState<T> reduced_rate(const ReducedState<T>& z, const Input<T>& u, const T& kappa, double wheelbase) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T along = z.v * cos(z.mu) / (1.0 - z.d * kappa);
  return {z.v * sin(z.mu), z.v * tan(u.delta) / wheelbase - kappa * along, u.a};
}

// One classical Runge-Kutta step of the reduced model, curvature held constant.
template <typename T>
ReducedState<T> rk4_step(const ReducedState<T>& z, const Input<T>& u, const T& kappa, double wheelbase, double ts) {
  const double half = ts / 2.0;
  const ReducedState<T> k1 = reduced_rate(z, u, kappa, wheelbase);
  const ReducedState<T> z2{z.d + half * k1.d, z.mu + half * k1.mu, z.v + half * k1.v};
  const ReducedState<T> k2 = reduced_rate(z2, u, kappa, wheelbase);
  const ReducedState<T> z3{z.d + half * k2.d, z.mu + half * k2.mu, z.v + half * k2.v};
  const ReducedState<T> k3 = reduced_rate(z3, u, kappa, wheelbase);
  const ReducedState<T> z4{z.d + ts * k3.d, z.mu + ts * k3.mu, z.v + ts * k3.v};
  const ReducedState<T> k4 = reduced_rate(z4, u, kappa, wheelbase);
  const double sixth = ts / 6.0;
  return {z.d + sixth * (k1.d + 2.0 * k2.d + 2.0 * k3.d + k4.d),
          z.mu + sixth * (k1.mu + 2.0 * k2.mu + 2.0 * k3.mu + k4.mu),
          z.v + sixth * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v)};
}

// Residual of the implicit trapezoidal step x+ = x + ts/2 (f(x,u) + f(x+,u)); zero
// when the pair (x, x+) is consistent. kappa and kappa_next are kappa(s), kappa(s+).
template <typename T>
PathState<T> trapezoid_residual(const PathState<T>& x, const PathState<T>& x_next, const Input<T>& u,
                                const T& kappa, const T& kappa_next, double wheelbase, double ts) {
  const PathState<T> f0 = path_rate(x, u, kappa, wheelbase);
  const PathState<T> f1 = path_rate(x_next, u, kappa_next, wheelbase);
  const double half = ts / 2.0;
  return {x_next.s - x.s - half * (f0.s + f1.s), x_next.d - x.d - half * (f0.d + f1.d),
          x_next.mu - x.mu - half * (f0.mu + f1.mu), x_next.v - x.v - half * (f0.v + f1.v)};
}

// Lateral acceleration of the kinematic model: the car drives a circle of radius
// L / tan(delta).
template <typename T>
T lateral_accel(const T& v, const T& delta, double wheelbase) {
  using std::tan;
  return v * v * tan(delta) / wheelbase;
}

}  // namespace advroad
