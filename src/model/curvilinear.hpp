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

// The floating-point forms below reproduce the reference implementation's kernels
// bit for bit (SPEC section 4); algebraically equal rewrites change some cells.
// The fast kernel algorithm evaluates RK4 stage by stage through these same pieces.

// Heading rate the steering gives: v tan(delta) / L.
template <typename T>
T steered_turn_rate(const T& v, const T& tan_delta, double wheelbase) {
  return v * tan_delta / wheelbase;
}

// Heading rate the path's curvature takes away: v cos(mu) / (1 - d kappa) * kappa.
template <typename T>
T path_turn_rate(const T& v, const T& cos_mu, const T& d, const T& kappa) {
  return v * cos_mu / (1.0 - d * kappa) * kappa;
}

// An RK4 stage's argument, per component: x + h y.
template <typename T>
T rk4_stage(const T& x, const T& y, double h) {
  return x + h * y;
}

// The RK4 update, per component: x + ts (k1/6 + k2/3 + k3/3 + k4/6).
template <typename T>
T rk4_combine(const T& x, const T& k1, const T& k2, const T& k3, const T& k4, double ts) {
  return x + ts * (k1 / 6.0 + k2 / 3.0 + k3 / 3.0 + k4 / 6.0);
}

// dz/dt of the reduced model:
// (v sin(mu), v tan(delta) / L - v cos(mu) / (1 - d kappa) * kappa, a).
template <typename T>
ReducedState<T> reduced_rate(const ReducedState<T>& z, const Input<T>& u, const T& kappa, double wheelbase) {
  using std::cos;
  using std::sin;
  using std::tan;
  return {z.v * sin(z.mu), steered_turn_rate(z.v, T(tan(u.delta)), wheelbase) - path_turn_rate(z.v, T(cos(z.mu)), z.d, kappa), u.a};
}

template <typename T>
ReducedState<T> rk4_stage(const ReducedState<T>& z, const ReducedState<T>& k, double h) {
  return {rk4_stage(z.d, k.d, h), rk4_stage(z.mu, k.mu, h), rk4_stage(z.v, k.v, h)};
}

// One classical Runge-Kutta step of the reduced model, curvature held constant.
template <typename T>
ReducedState<T> rk4_step(const ReducedState<T>& z, const Input<T>& u, const T& kappa, double wheelbase, double ts) {
  const ReducedState<T> k1 = reduced_rate(z, u, kappa, wheelbase);
  const ReducedState<T> k2 = reduced_rate(rk4_stage(z, k1, ts / 2), u, kappa, wheelbase);
  const ReducedState<T> k3 = reduced_rate(rk4_stage(z, k2, ts / 2), u, kappa, wheelbase);
  const ReducedState<T> k4 = reduced_rate(rk4_stage(z, k3, ts), u, kappa, wheelbase);
  return {rk4_combine(z.d, k1.d, k2.d, k3.d, k4.d, ts), rk4_combine(z.mu, k1.mu, k2.mu, k3.mu, k4.mu, ts),
          rk4_combine(z.v, k1.v, k2.v, k3.v, k4.v, ts)};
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
