#pragma once
// The path-following optimal control problem of SPEC section 3, described once as
// separate pieces (model, cost, constraints, terminal set), acados/OCS2-style. Every
// piece is a templated scalar function; the Ipopt adapter (nlp.hpp) differentiates
// them with AutoDiff and assembles the sparse NLP.
//
// Discretisation: nodes x_0..x_{N+1}, inputs u_0..u_N, trapezoidal dynamics
//   x_{k+1} = x_k + Ts/2 (f(x_k, u_k) + f(x_{k+1}, u_k)),  k = 0..N.
// f depends on (s, d, mu, v, delta) except dv = a, which is linear; so each stage is
// two 5-variable "halves" f(x_k, delta_k), f(x_{k+1}, delta_k) plus a linear part.
#include <array>
#include <cmath>

#include "model/curvilinear.hpp"
#include "model/road_constraint.hpp"
#include "model/vehicle.hpp"
#include "mpc/mpc_config.hpp"
#include "road/road_view.hpp"

namespace advroad::mpc {

// ---------------------------------------------------------------------------------
// Variable and row layout. Variables are interleaved per node so that the KKT matrix
// is banded: [s d mu v delta a]_0 ... [s d mu v delta a]_N [s d mu v]_{N+1}.
// Rows are grouped per stage (the rows of every stage piece, in the pieces' order,
// see nlp.hpp), then the terminal pieces' rows.
// ---------------------------------------------------------------------------------
// Local index of each variable within a node.
constexpr int kS = 0, kD = 1, kMu = 2, kV = 3, kDelta = 4, kA = 5;

// A piece of the OCP (ocp_piece.hpp) has one instance per stage k = 0..N, or one at
// the terminal node N+1.
enum class PieceKind { stage, terminal };

struct OcpLayout {
  static constexpr int kNodeVars = 6;

  int N = 0;              // last input index; N + 1 stages, N + 2 nodes
  int stage_rows = 0;     // rows per stage (set by the assembler from its pieces)
  int terminal_rows = 0;  // rows of the terminal pieces

  int num_nodes() const { return N + 2; }
  int num_stages() const { return N + 1; }
  int num_vars() const { return kNodeVars * (N + 1) + 4; }
  int var(int node, int local) const { return kNodeVars * node + local; }
  int stage_row(int stage) const { return stage_rows * stage; }
  int terminal_row() const { return stage_rows * (N + 1); }
  int num_rows() const { return terminal_row() + terminal_rows; }
  int instances(PieceKind kind) const { return kind == PieceKind::stage ? N + 1 : 1; }
};

// ---------------------------------------------------------------------------------
// Model
// ---------------------------------------------------------------------------------

// kappa(s) as a T, exact to second order about the point s_at where c was sampled: with
// s_at the value of s, kappa, dkappa/ds and d2kappa/ds2 are all exact.
template <typename T>
T curvature_near(const T& s, const CurvatureSample& c, double s_at) {
  const T ds = s - s_at;
  return c.kappa + c.dkappa * ds + 0.5 * c.ddkappa * ds * ds;
}

// Variables of one trapezoid half: the state at one end of the stage and the stage's
// steering angle.
constexpr int kHalfS = 0, kHalfD = 1, kHalfMu = 2, kHalfV = 3, kHalfDelta = 4;
using HalfPoint = std::array<double, 5>;

// The nonlinear rates (ds, dd, dmu) of the kinematic model at one half.
template <typename T>
std::array<T, 3> nonlinear_rates(const std::array<T, 5>& y, const CurvatureSample& c, double s_at, double wheelbase) {
  const PathState<T> x{y[kHalfS], y[kHalfD], y[kHalfMu], y[kHalfV]};
  const Input<T> u{y[kHalfDelta], T(0.0)};
  const PathState<T> rate = path_rate(x, u, curvature_near(y[kHalfS], c, s_at), wheelbase);
  return {rate.s, rate.d, rate.mu};
}

// ---------------------------------------------------------------------------------
// Cost (SPEC section 3). Split by arguments so that constant-Hessian parts are
// differentiated once, not at every iteration.
// ---------------------------------------------------------------------------------

// q_d d^2 + q_mu mu^2 (stages 0..N).
template <typename T>
T tracking_cost(const T& d, const T& mu, const MpcWeights& w) {
  return w.q_d * d * d + w.q_mu * mu * mu;
}

// q_lat a_lat^2, a_lat = v^2 tan(delta) / L: the only non-quadratic cost term.
template <typename T>
T lateral_comfort_cost(const T& v, const T& delta, const MpcWeights& w, double wheelbase) {
  const T a_lat = lateral_accel(v, delta, wheelbase);
  return w.q_lat * a_lat * a_lat;
}

// q_long a^2.
template <typename T>
T longitudinal_comfort_cost(const T& a, const MpcWeights& w) {
  return w.q_long * a * a;
}

// q_ddelta (delta_k - delta_{k-1})^2 + q_da (a_k - a_{k-1})^2; u_{-1} = last applied.
template <typename T>
T input_rate_cost(const T& delta, const T& a, const T& delta_prev, const T& a_prev, const MpcWeights& w) {
  const T dd = delta - delta_prev;
  const T da = a - a_prev;
  return w.q_ddelta * dd * dd + w.q_da * da * da;
}

// q_d_terminal d^2 + q_mu_terminal mu^2 - q_progress s_{N+1}.
template <typename T>
T terminal_cost(const T& s, const T& d, const T& mu, const MpcWeights& w) {
  return w.q_d_terminal * d * d + w.q_mu_terminal * mu * mu - w.q_progress * s;
}

// ---------------------------------------------------------------------------------
// Constraints
// ---------------------------------------------------------------------------------

// U(v): (v^2 tan(delta)/L)^2 + a^2 <= a_max^2 (delta and a ranges are variable bounds).
template <typename T>
T combined_accel_sq(const T& v, const T& delta, const T& a, double wheelbase) {
  const T a_lat = lateral_accel(v, delta, wheelbase);
  return a_lat * a_lat + a * a;
}

// The road constraint is road_constraints() of model/road_constraint.hpp (four smooth
// rows <= 0 for nodes 1..N+1; x_0 is the measurement and not constrained).

// Z_DD speed bound v <= sqrt(a_max (1 - |d kmax|) / kmax) as two smooth rows <= 0,
// multiplied by kmax > 0 so that kmax = 0 degrades to the trivial -a_max <= 0 instead of
// dividing by zero (then only v <= v_bar, a variable bound, remains):
//   kmax v^2 - a_max (1 - d kmax) <= 0,   kmax v^2 - a_max (1 + d kmax) <= 0.
template <typename T>
std::array<T, 2> dd_speed_rows(const T& d, const T& v, double kmax, double a_max) {
  const T kv2 = kmax * v * v;
  return {kv2 - a_max * (1.0 - d * kmax), kv2 - a_max * (1.0 + d * kmax)};
}

}  // namespace advroad::mpc
