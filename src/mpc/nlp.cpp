#include "mpc/nlp.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "mpc/autodiff.hpp"

namespace advroad::mpc {
namespace {

constexpr double kInf = 2e19;  // beyond Ipopt's nlp_{lower,upper}_bound_inf

// Lower-triangle pattern within one node (s d mu v delta a): slot number or -1.
// Zero entries: (delta, s|d|mu) (the steering enters only through v tan(delta)/L),
// (a, anything but a) (a enters linearly except in a^2 terms).
constexpr int kIntraSlot[6][6] = {
    {0, -1, -1, -1, -1, -1},    // s
    {1, 2, -1, -1, -1, -1},     // d
    {3, 4, 5, -1, -1, -1},      // mu
    {6, 7, 8, 9, -1, -1},       // v
    {-1, -1, -1, 10, 11, -1},   // delta
    {-1, -1, -1, -1, -1, 12}};  // a
constexpr int kIntraEntries = 13;
constexpr int kStateIntraEntries = 10;  // the s..v block, all a terminal node has
constexpr int kCrossEntries = 3;        // (v, delta_prev), (delta, delta_prev), (a, a_prev)

// Jacobian entries per stage: trapezoid rows 8 + 6 + 9 + 3, U(v) 3, road 4 x 2.
constexpr int kStageJacobianEntries = 26 + 3 + 8;

}  // namespace

PathFollowingNlp::PathFollowingNlp(int N, double ts, TerminalVariant variant, const VehicleParams& car,
                                   const MpcWeights& weights, std::shared_ptr<const SmoothTerminalFunction> network)
    : ts_(ts), car_(car), weights_(weights), network_(std::move(network)) {
  layout_.N = N;
  const bool dd_rows = variant == TerminalVariant::dd_fixed || variant == TerminalVariant::dd_adaptive ||
                       variant == TerminalVariant::nndk_adaptive;
  layout_.terminal_dd_rows = dd_rows ? 2 : 0;
  layout_.terminal_nn_rows = variant == TerminalVariant::nndk_adaptive ? 1 : 0;

  const int nodes = layout_.num_nodes();
  data_.speed_limit.assign(nodes, car.v_cap);
  data_.lanes.assign(nodes, LaneWidths{});
  curvature_.assign(nodes, CurvatureSample{});
  node_s_.assign(nodes, 0.0);
  start_.x.assign(layout_.num_vars(), 0.0);
  start_.z_lower.assign(layout_.num_vars(), 0.0);
  start_.z_upper.assign(layout_.num_vars(), 0.0);
  start_.lambda.assign(layout_.num_rows(), 0.0);
  solution_ = start_;
  scratch_xl_.resize(layout_.num_vars());
  scratch_xu_.resize(layout_.num_vars());
  scratch_gl_.resize(layout_.num_rows());
  scratch_gu_.resize(layout_.num_rows());
  scratch_g_.resize(layout_.num_rows());
  scratch_lambda_.resize(layout_.num_rows());
  build_structure();
  build_constant_hessian();
  scratch_jac_.resize(jac_rows_.size());
  road_active_.assign(nodes, 1);
  update_active_rows();
}

// ---------------------------------------------------------------------------------
// Structure
// ---------------------------------------------------------------------------------

int PathFollowingNlp::node_offset(int node) const {
  return node == 0 ? 0 : kIntraEntries + (kIntraEntries + kCrossEntries) * (node - 1);
}

int PathFollowingNlp::intra_slot(int node, int i, int j) const {
  if (i < j) std::swap(i, j);
  const int local = kIntraSlot[i][j];
  if (local < 0) return -1;
  if (node == layout_.N + 1 && local >= kStateIntraEntries) return -1;
  return node_offset(node) + local;
}

int PathFollowingNlp::cross_v_delta_slot(int node) const {
  return node_offset(node) + (node == layout_.N + 1 ? kStateIntraEntries : kIntraEntries);
}

int PathFollowingNlp::cross_rate_slot(int node, int input) const {
  return node_offset(node) + kIntraEntries + (input == kDelta ? 1 : 2);
}

void PathFollowingNlp::build_structure() {
  const OcpLayout& L = layout_;
  auto jac = [&](int row, int col) {
    jac_rows_.push_back(row);
    jac_cols_.push_back(col);
  };
  for (int k = 0; k <= L.N; ++k) {
    const int r = L.stage_row(k);
    const int a = k, b = k + 1;  // nodes at the two ends of the stage
    for (int i : {kS, kD, kMu, kV}) jac(r + 0, L.var(a, i));
    for (int i : {kS, kD, kMu, kV}) jac(r + 0, L.var(b, i));
    for (int i : {kD, kMu, kV}) jac(r + 1, L.var(a, i));
    for (int i : {kD, kMu, kV}) jac(r + 1, L.var(b, i));
    for (int i : {kS, kD, kMu, kV, kDelta}) jac(r + 2, L.var(a, i));
    for (int i : {kS, kD, kMu, kV}) jac(r + 2, L.var(b, i));
    jac(r + 3, L.var(a, kV));
    jac(r + 3, L.var(a, kA));
    jac(r + 3, L.var(b, kV));
    for (int i : {kV, kDelta, kA}) jac(r + OcpLayout::kInputSetRow, L.var(a, i));
    for (int q = 0; q < 4; ++q) {
      jac(r + OcpLayout::kRoadRow + q, L.var(b, kD));
      jac(r + OcpLayout::kRoadRow + q, L.var(b, kMu));
    }
  }
  assert(static_cast<int>(jac_rows_.size()) == kStageJacobianEntries * L.num_stages());
  const int terminal = L.N + 1;
  int row = L.terminal_row();
  for (int q = 0; q < L.terminal_dd_rows; ++q, ++row) {
    jac(row, L.var(terminal, kD));
    jac(row, L.var(terminal, kV));
  }
  for (int q = 0; q < L.terminal_nn_rows; ++q, ++row) {
    for (int i : {kD, kMu, kV}) jac(row, L.var(terminal, i));
  }

  // Hessian lower triangle, in slot order.
  constexpr int kPairs[kIntraEntries][2] = {{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}, {2, 2}, {3, 0},
                                            {3, 1}, {3, 2}, {3, 3}, {4, 3}, {4, 4}, {5, 5}};
  auto hess = [&](int row, int col) {
    hess_rows_.push_back(row);
    hess_cols_.push_back(col);
  };
  for (int k = 0; k <= terminal; ++k) {
    assert(static_cast<int>(hess_rows_.size()) == node_offset(k));
    const int entries = k == terminal ? kStateIntraEntries : kIntraEntries;
    for (int e = 0; e < entries; ++e) hess(L.var(k, kPairs[e][0]), L.var(k, kPairs[e][1]));
    if (k >= 1) hess(L.var(k, kV), L.var(k - 1, kDelta));
    if (k >= 1 && k < terminal) {
      hess(L.var(k, kDelta), L.var(k - 1, kDelta));
      hess(L.var(k, kA), L.var(k - 1, kA));
    }
  }
}

// The quadratic cost terms have constant Hessians: differentiate them once (any point
// will do) and scale by the objective factor at every evaluation.
void PathFollowingNlp::build_constant_hessian() {
  constant_hessian_.assign(hess_rows_.size(), 0.0);
  const MpcWeights& w = weights_;
  HessianMatrix<2> h_track;
  hessian<2>([&](const auto& y) { return tracking_cost(y[0], y[1], w); }, {0.0, 0.0}, h_track);
  HessianMatrix<1> h_long;
  hessian<1>([&](const auto& y) { return longitudinal_comfort_cost(y[0], w); }, {0.0}, h_long);
  HessianMatrix<4> h_rate;  // (delta, a, delta_prev, a_prev)
  hessian<4>([&](const auto& y) { return input_rate_cost(y[0], y[1], y[2], y[3], w); }, {0.0, 0.0, 0.0, 0.0},
             h_rate);
  HessianMatrix<3> h_term;  // (s, d, mu)
  hessian<3>([&](const auto& y) { return terminal_cost(y[0], y[1], y[2], w); }, {0.0, 0.0, 0.0}, h_term);

  double* H = constant_hessian_.data();
  for (int k = 0; k <= layout_.N; ++k) {
    H[intra_slot(k, kD, kD)] += h_track(0, 0);
    H[intra_slot(k, kMu, kD)] += h_track(1, 0);
    H[intra_slot(k, kMu, kMu)] += h_track(1, 1);
    H[intra_slot(k, kA, kA)] += h_long(0, 0);
    H[intra_slot(k, kDelta, kDelta)] += h_rate(0, 0);
    H[intra_slot(k, kA, kA)] += h_rate(1, 1);
    if (k >= 1) {  // u_{-1} is data, not a variable
      H[intra_slot(k - 1, kDelta, kDelta)] += h_rate(2, 2);
      H[intra_slot(k - 1, kA, kA)] += h_rate(3, 3);
      H[cross_rate_slot(k, kDelta)] += h_rate(2, 0);
      H[cross_rate_slot(k, kA)] += h_rate(3, 1);
    }
  }
  const int t = layout_.N + 1;
  const int term_vars[3] = {kS, kD, kMu};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= i; ++j) H[intra_slot(t, term_vars[i], term_vars[j])] += h_term(i, j);
}

// ---------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------

// Curvature depends on x only through the s_k, so the cache is keyed on them rather
// than on Ipopt's new_x flag (eval_f may be the call that saw new_x = true).
void PathFollowingNlp::update_curvature(const double* x) {
  for (int k = 0; k < layout_.num_nodes(); ++k) {
    const double s = x[layout_.var(k, kS)];
    if (curvature_valid_ && s == node_s_[k]) continue;
    node_s_[k] = s;
    curvature_[k] = data_.road->curvature(s);
  }
  curvature_valid_ = true;
}

HalfPoint PathFollowingNlp::half_point(const double* x, int node, int stage) const {
  const int b = layout_.var(node, 0);
  return {x[b + kS], x[b + kD], x[b + kMu], x[b + kV], x[layout_.var(stage, kDelta)]};
}

double PathFollowingNlp::accel_limit() const {
  return data_.accel_limit > 0.0 ? data_.accel_limit : car_.a_comb_max;
}

// The network learnt the kernel of U(v) with the car's a_max. For a_max' = f a_max the
// kernel is, up to the discrete-time input grid of the kernel game, the same set with
// speeds scaled by sqrt(f) (time scaled by 1/sqrt(f): the same paths, every
// acceleration times f), so the row is h(d, mu, v / sqrt(f)); f = 1 is the network as is.
double PathFollowingNlp::network_value(const double* zt, Eigen::Vector3d* gradient, Eigen::Matrix3d* hessian) const {
  const double scale = std::sqrt(car_.a_comb_max / accel_limit());
  const double h = network_->evaluate({zt[kD], zt[kMu], zt[kV] * scale}, data_.kmax, gradient, hessian);
  if (gradient) (*gradient)(2) *= scale;
  if (hessian) {
    hessian->row(2) *= scale;
    hessian->col(2) *= scale;
  }
  return h;
}

double PathFollowingNlp::effective_dd_kmax() const {
  return data_.terminal_mode == TerminalMode::discriminating_domain ? data_.kmax : 0.0;
}

void PathFollowingNlp::bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  const OcpLayout& L = layout_;
  const double lateral_reach = car_.rear_to_centre * std::sin(car_.mu_max);
  // U(v) implies |a| <= a_max. A box bound on a that U(v) already implies is relaxed:
  // with both active (full acceleration on a straight) the constraint gradients are
  // parallel, LICQ fails and the interior point takes short steps (measured: 4.4 -> 2
  // iterations per warm solve on a straight, N = 40).
  const double a_max = car_.a_comb_max;
  const double accel_lower = car_.accel_min <= -a_max ? -2.0 * a_max : car_.accel_min;
  const double accel_upper = car_.accel_max >= a_max ? 2.0 * a_max : car_.accel_max;
  for (int k = 0; k <= L.N + 1; ++k) {
    const int b = L.var(k, 0);
    if (k == 0) {
      const double x0[4] = {data_.x0.s, data_.x0.d, data_.x0.mu, data_.x0.v};
      for (int i = 0; i < 4; ++i) x_l[b + i] = x_u[b + i] = x0[i];
    } else {
      // The d bounds are implied by the road rows (C_w > 0); they only keep iterates
      // away from 1 - d kappa = 0.
      x_l[b + kS] = -kInf;
      x_u[b + kS] = kInf;
      x_l[b + kD] = -(data_.lanes[k].right + lateral_reach);
      x_u[b + kD] = data_.lanes[k].left + lateral_reach;
      x_l[b + kMu] = -car_.mu_max;
      x_u[b + kMu] = car_.mu_max;
      x_l[b + kV] = 0.0;
      x_u[b + kV] = std::max(0.0, data_.speed_limit[k]);
    }
    if (k <= L.N) {
      x_l[b + kDelta] = -car_.delta_max;
      x_u[b + kDelta] = car_.delta_max;
      x_l[b + kA] = accel_lower;
      x_u[b + kA] = accel_upper;
    }
  }
  const int t = L.var(L.N + 1, 0);
  switch (data_.terminal_mode) {
    case TerminalMode::none:
      break;
    case TerminalMode::network:  // the kernel's speed cap, as in Z_DD
      x_u[t + kV] = std::max(0.0, std::min(x_u[t + kV], data_.v_bar));
      break;
    case TerminalMode::zero_velocity:
      x_l[t + kV] = x_u[t + kV] = 0.0;
      break;
    case TerminalMode::discriminating_domain: {
      const LaneWidths& lane = data_.lanes[L.N + 1];
      x_l[t + kMu] = x_u[t + kMu] = 0.0;
      x_l[t + kD] = -(lane.right - car_.half_width());
      x_u[t + kD] = lane.left - car_.half_width();
      x_u[t + kV] = std::max(0.0, std::min(x_u[t + kV], data_.v_bar));
      break;
    }
  }
  const double a2 = accel_limit() * accel_limit();
  for (int k = 0; k <= L.N; ++k) {
    const int r = L.stage_row(k);
    for (int q = 0; q < OcpLayout::kDynamicsRows; ++q) g_l[r + q] = g_u[r + q] = 0.0;
    g_l[r + OcpLayout::kInputSetRow] = -kInf;
    g_u[r + OcpLayout::kInputSetRow] = a2;
    for (int q = 0; q < 4; ++q) {
      g_l[r + OcpLayout::kRoadRow + q] = -kInf;
      g_u[r + OcpLayout::kRoadRow + q] = 0.0;
    }
  }
  int row = L.terminal_row();
  for (int q = 0; q < L.terminal_dd_rows; ++q, ++row) {
    g_l[row] = -kInf;
    g_u[row] = 0.0;
  }
  for (int q = 0; q < L.terminal_nn_rows; ++q, ++row) {
    // Inactive (Z_DD fallback): the row evaluates to 0, strictly inside [-1, 1].
    const bool active = data_.terminal_mode == TerminalMode::network;
    g_l[row] = active ? data_.nn_cutoff : -1.0;
    g_u[row] = active ? kInf : 1.0;
  }
}

double PathFollowingNlp::violation(const double* x) {
  const int n = layout_.num_vars(), m = layout_.num_rows();
  bounds(scratch_xl_.data(), scratch_xu_.data(), scratch_gl_.data(), scratch_gu_.data());
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return std::numeric_limits<double>::infinity();
    worst = std::max({worst, scratch_xl_[i] - x[i], x[i] - scratch_xu_[i]});
  }
  full_constraints(x, scratch_g_.data());
  for (int j = 0; j < m; ++j) {
    if (!std::isfinite(scratch_g_[j])) return std::numeric_limits<double>::infinity();
    worst = std::max({worst, scratch_gl_[j] - scratch_g_[j], scratch_g_[j] - scratch_gu_[j]});
  }
  return worst;
}

void PathFollowingNlp::update_active_rows() {
  const OcpLayout& L = layout_;
  active_rows_.clear();
  full_to_active_.assign(L.num_rows(), -1);
  for (int row = 0; row < L.num_rows(); ++row) {
    const bool road_row = row < L.terminal_row() && row % OcpLayout::kStageRows >= OcpLayout::kRoadRow;
    if (road_row && !road_active_[row / OcpLayout::kStageRows + 1]) continue;
    full_to_active_[row] = static_cast<int>(active_rows_.size());
    active_rows_.push_back(row);
  }
  active_jac_.clear();
  for (std::size_t e = 0; e < jac_rows_.size(); ++e)
    if (full_to_active_[jac_rows_[e]] >= 0) active_jac_.push_back(static_cast<int>(e));
}

double PathFollowingNlp::road_margin(const double* x, int node) const {
  const LaneWidths& lane = data_.lanes[node];
  const double* z = x + layout_.var(node, 0);
  const std::array<double, 4> g = road_constraints(z[kD], z[kMu], car_, lane.left, lane.right);
  return -*std::max_element(g.begin(), g.end());
}

bool PathFollowingNlp::screen_road_rows(const double* x, double margin) {
  bool changed = false;
  for (int k = 1; k < layout_.num_nodes(); ++k) {
    const char active = margin <= 0.0 || road_margin(x, k) < margin;
    changed |= active != road_active_[k];
    road_active_[k] = active;
  }
  if (changed) update_active_rows();
  return changed;
}

int PathFollowingNlp::activate_violated_road_rows(const double* x, double min_margin) {
  int added = 0;
  for (int k = 1; k < layout_.num_nodes(); ++k) {
    if (road_active_[k] || road_margin(x, k) >= min_margin) continue;
    // The neighbours too: the solution moves smoothly along the horizon.
    for (int j = std::max(1, k - 2); j <= std::min(layout_.num_nodes() - 1, k + 2); ++j) {
      added += !road_active_[j];
      road_active_[j] = 1;
    }
  }
  if (added > 0) update_active_rows();
  return added;
}

// ---------------------------------------------------------------------------------
// Ipopt::TNLP
// ---------------------------------------------------------------------------------

bool PathFollowingNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = layout_.num_vars();
  m = static_cast<Ipopt::Index>(active_rows_.size());
  nnz_jac_g = static_cast<Ipopt::Index>(active_jac_.size());
  nnz_h_lag = static_cast<Ipopt::Index>(hess_rows_.size());
  index_style = C_STYLE;
  return true;
}

bool PathFollowingNlp::get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index,
                                       Ipopt::Number* g_l, Ipopt::Number* g_u) {
  curvature_valid_ = false;  // a new solve: the road may have changed
  bounds(x_l, x_u, scratch_gl_.data(), scratch_gu_.data());
  for (std::size_t r = 0; r < active_rows_.size(); ++r) {
    g_l[r] = scratch_gl_[active_rows_[r]];
    g_u[r] = scratch_gu_[active_rows_[r]];
  }
  return true;
}

bool PathFollowingNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index,
                                          bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) std::copy(start_.x.begin(), start_.x.begin() + n, x);
  if ((init_z || init_lambda) && !start_.has_duals) return false;
  if (init_z) {
    std::copy(start_.z_lower.begin(), start_.z_lower.begin() + n, z_L);
    std::copy(start_.z_upper.begin(), start_.z_upper.begin() + n, z_U);
  }
  if (init_lambda)
    for (std::size_t r = 0; r < active_rows_.size(); ++r) lambda[r] = start_.lambda[active_rows_[r]];
  return true;
}

bool PathFollowingNlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  const OcpLayout& L = layout_;
  const MpcWeights& w = weights_;
  double f = 0.0;
  double delta_prev = data_.u_prev.delta, a_prev = data_.u_prev.a;
  for (int k = 0; k <= L.N; ++k) {
    const double* z = x + L.var(k, 0);
    f += tracking_cost(z[kD], z[kMu], w) + lateral_comfort_cost(z[kV], z[kDelta], w, car_.wheelbase) +
         longitudinal_comfort_cost(z[kA], w) + input_rate_cost(z[kDelta], z[kA], delta_prev, a_prev, w);
    delta_prev = z[kDelta];
    a_prev = z[kA];
  }
  const double* t = x + L.var(L.N + 1, 0);
  f += terminal_cost(t[kS], t[kD], t[kMu], w);
  obj_value = f;
  return std::isfinite(f);
}

bool PathFollowingNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  const OcpLayout& L = layout_;
  const MpcWeights& w = weights_;
  const double wheelbase = car_.wheelbase;
  std::fill(grad_f, grad_f + n, 0.0);
  double delta_prev = data_.u_prev.delta, a_prev = data_.u_prev.a;
  for (int k = 0; k <= L.N; ++k) {
    const int b = L.var(k, 0);
    const double* z = x + b;
    Gradient<2> g2;
    value_and_gradient<2>([&](const auto& y) { return tracking_cost(y[0], y[1], w); }, {z[kD], z[kMu]}, g2);
    grad_f[b + kD] += g2(0);
    grad_f[b + kMu] += g2(1);
    value_and_gradient<2>([&](const auto& y) { return lateral_comfort_cost(y[0], y[1], w, wheelbase); },
                          {z[kV], z[kDelta]}, g2);
    grad_f[b + kV] += g2(0);
    grad_f[b + kDelta] += g2(1);
    Gradient<1> g1;
    value_and_gradient<1>([&](const auto& y) { return longitudinal_comfort_cost(y[0], w); }, {z[kA]}, g1);
    grad_f[b + kA] += g1(0);
    Gradient<4> g4;
    value_and_gradient<4>([&](const auto& y) { return input_rate_cost(y[0], y[1], y[2], y[3], w); },
                          {z[kDelta], z[kA], delta_prev, a_prev}, g4);
    grad_f[b + kDelta] += g4(0);
    grad_f[b + kA] += g4(1);
    if (k >= 1) {
      grad_f[b - OcpLayout::kNodeVars + kDelta] += g4(2);
      grad_f[b - OcpLayout::kNodeVars + kA] += g4(3);
    }
    delta_prev = z[kDelta];
    a_prev = z[kA];
  }
  const int t = L.var(L.N + 1, 0);
  Gradient<3> g3;
  value_and_gradient<3>([&](const auto& y) { return terminal_cost(y[0], y[1], y[2], w); },
                        {x[t + kS], x[t + kD], x[t + kMu]}, g3);
  grad_f[t + kS] += g3(0);
  grad_f[t + kD] += g3(1);
  grad_f[t + kMu] += g3(2);
  return true;
}

bool PathFollowingNlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) {
  full_constraints(x, scratch_g_.data());
  for (std::size_t r = 0; r < active_rows_.size(); ++r) g[r] = scratch_g_[active_rows_[r]];
  return true;
}

void PathFollowingNlp::full_constraints(const double* x, double* g) {
  update_curvature(x);
  const OcpLayout& L = layout_;
  for (int k = 0; k <= L.N; ++k) {
    const double* za = x + L.var(k, 0);
    const double* zb = x + L.var(k + 1, 0);
    const PathState<double> xa{za[kS], za[kD], za[kMu], za[kV]};
    const PathState<double> xb{zb[kS], zb[kD], zb[kMu], zb[kV]};
    const Input<double> u{za[kDelta], za[kA]};
    const PathState<double> r =
        trapezoid_residual(xa, xb, u, curvature_[k].kappa, curvature_[k + 1].kappa, car_.wheelbase, ts_);
    double* gs = g + L.stage_row(k);
    gs[0] = r.s;
    gs[1] = r.d;
    gs[2] = r.mu;
    gs[3] = r.v;
    gs[OcpLayout::kInputSetRow] = combined_accel_sq(za[kV], za[kDelta], za[kA], car_.wheelbase);
    const LaneWidths& lane = data_.lanes[k + 1];
    const std::array<double, 4> road = road_constraints(zb[kD], zb[kMu], car_, lane.left, lane.right);
    for (int q = 0; q < 4; ++q) gs[OcpLayout::kRoadRow + q] = road[q];
  }
  const double* zt = x + L.var(L.N + 1, 0);
  int row = L.terminal_row();
  if (L.terminal_dd_rows > 0) {
    const std::array<double, 2> dd = dd_speed_rows(zt[kD], zt[kV], effective_dd_kmax(), accel_limit());
    g[row++] = dd[0];
    g[row++] = dd[1];
  }
  if (L.terminal_nn_rows > 0) {
    g[row++] = data_.terminal_mode == TerminalMode::network ? network_value(zt, nullptr, nullptr) : 0.0;
  }
}

bool PathFollowingNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    for (std::size_t e = 0; e < active_jac_.size(); ++e) {
      iRow[e] = full_to_active_[jac_rows_[active_jac_[e]]];
      jCol[e] = jac_cols_[active_jac_[e]];
    }
    return true;
  }
  full_jacobian(x, scratch_jac_.data());
  for (std::size_t e = 0; e < active_jac_.size(); ++e) values[e] = scratch_jac_[active_jac_[e]];
  return true;
}

void PathFollowingNlp::full_jacobian(const double* x, double* values) {
  update_curvature(x);
  const OcpLayout& L = layout_;
  const double h = ts_ / 2.0;
  const double wheelbase = car_.wheelbase;
  double* v = values;
  for (int k = 0; k <= L.N; ++k) {
    std::array<double, 3> rates;
    Eigen::Matrix<double, 3, 5> JL, JR;
    const CurvatureSample& ca = curvature_[k];
    const CurvatureSample& cb = curvature_[k + 1];
    const double sa = node_s_[k], sb = node_s_[k + 1];
    value_and_jacobian<5, 3>([&](const auto& y) { return nonlinear_rates(y, ca, sa, wheelbase); },
                             half_point(x, k, k), rates, JL);
    value_and_jacobian<5, 3>([&](const auto& y) { return nonlinear_rates(y, cb, sb, wheelbase); },
                             half_point(x, k + 1, k), rates, JR);
    // ds row: x_k (s d mu v), x_{k+1} (s d mu v)
    *v++ = -1.0 - h * JL(0, 0);
    *v++ = -h * JL(0, 1);
    *v++ = -h * JL(0, 2);
    *v++ = -h * JL(0, 3);
    *v++ = 1.0 - h * JR(0, 0);
    *v++ = -h * JR(0, 1);
    *v++ = -h * JR(0, 2);
    *v++ = -h * JR(0, 3);
    // dd row: x_k (d mu v), x_{k+1} (d mu v)
    *v++ = -1.0 - h * JL(1, 1);
    *v++ = -h * JL(1, 2);
    *v++ = -h * JL(1, 3);
    *v++ = 1.0 - h * JR(1, 1);
    *v++ = -h * JR(1, 2);
    *v++ = -h * JR(1, 3);
    // dmu row: x_k (s d mu v), delta_k, x_{k+1} (s d mu v)
    *v++ = -h * JL(2, 0);
    *v++ = -h * JL(2, 1);
    *v++ = -1.0 - h * JL(2, 2);
    *v++ = -h * JL(2, 3);
    *v++ = -h * (JL(2, 4) + JR(2, 4));
    *v++ = -h * JR(2, 0);
    *v++ = -h * JR(2, 1);
    *v++ = 1.0 - h * JR(2, 2);
    *v++ = -h * JR(2, 3);
    // dv row: v_k, a_k, v_{k+1}
    *v++ = -1.0;
    *v++ = -ts_;
    *v++ = 1.0;
    // U(v_k): (v, delta, a)
    const double* za = x + L.var(k, 0);
    Gradient<3> gu;
    value_and_gradient<3>([&](const auto& y) { return combined_accel_sq(y[0], y[1], y[2], wheelbase); },
                          {za[kV], za[kDelta], za[kA]}, gu);
    *v++ = gu(0);
    *v++ = gu(1);
    *v++ = gu(2);
    // Road rows of x_{k+1}: (d, mu)
    const double* zb = x + L.var(k + 1, 0);
    const LaneWidths& lane = data_.lanes[k + 1];
    std::array<double, 4> road;
    Eigen::Matrix<double, 4, 2> JRoad;
    value_and_jacobian<2, 4>([&](const auto& y) { return road_constraints(y[0], y[1], car_, lane.left, lane.right); },
                             {zb[kD], zb[kMu]}, road, JRoad);
    for (int q = 0; q < 4; ++q) {
      *v++ = JRoad(q, 0);
      *v++ = JRoad(q, 1);
    }
  }
  const double* zt = x + L.var(L.N + 1, 0);
  if (L.terminal_dd_rows > 0) {
    const double kmax = effective_dd_kmax(), a_max = accel_limit();
    std::array<double, 2> dd;
    Eigen::Matrix<double, 2, 2> JDD;  // rows x (d, v)
    value_and_jacobian<2, 2>([&](const auto& y) { return dd_speed_rows(y[0], y[1], kmax, a_max); },
                             {zt[kD], zt[kV]}, dd, JDD);
    for (int q = 0; q < 2; ++q) {
      *v++ = JDD(q, 0);
      *v++ = JDD(q, 1);
    }
  }
  if (L.terminal_nn_rows > 0) {
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    if (data_.terminal_mode == TerminalMode::network)
      network_value(zt, &grad, nullptr);
    for (int i = 0; i < 3; ++i) *v++ = grad(i);
  }
  assert(v - values == static_cast<std::ptrdiff_t>(jac_rows_.size()));
}

// Adds the second derivatives of the trapezoid rates evaluated at node j: -Ts/2 times
// the multiplier-weighted rates of the halves that touch it (the right half of stage
// j-1 and the left half of stage j, each with its own delta). Over the node's state
// (s, d, mu, v) the rates' second derivatives do not depend on delta (it enters only
// through v tan(delta) / L, linear in v), so one Hessian over the state with the two
// halves' multipliers summed serves both; each half then adds its (v, delta) and
// (delta, delta) terms from a Hessian over (v, delta) alone. Compared with one
// 5-variable Hessian per half: the same values (up to round-off), eval_h 9.4 -> 3.1 %
// of a city run's CPU time (perf).
void PathFollowingNlp::add_node_rate_hessian(const double* x, int node, const double* lambda, double* values) const {
  const OcpLayout& L = layout_;
  const CurvatureSample& c = curvature_[node];
  const double s_at = node_s_[node];
  const double wheelbase = car_.wheelbase;
  const double h = ts_ / 2.0;
  const double* z = x + L.var(node, 0);
  const int first_stage = std::max(node - 1, 0), last_stage = std::min(node, L.N);
  // -Ts/2 lambda of each half's rate rows, and their sum over the halves.
  std::array<std::array<double, 3>, 2> half_w{};
  std::array<double, 3> w{0.0, 0.0, 0.0};
  for (int stage = first_stage; stage <= last_stage; ++stage)
    for (int i = 0; i < 3; ++i) {
      half_w[stage - first_stage][i] = -h * lambda[L.stage_row(stage) + i];
      w[i] += half_w[stage - first_stage][i];
    }

  // Any delta gives the same state block; the first half's is used.
  const double delta_any = x[L.var(first_stage, kDelta)];
  HessianMatrix<4> HS;
  hessian<4>(
      [&](const auto& y) -> ScalarOf<decltype(y)> {
        using T = ScalarOf<decltype(y)>;
        const auto r = nonlinear_rates<T>({y[0], y[1], y[2], y[3], T(delta_any)}, c, s_at, wheelbase);
        return w[0] * r[0] + w[1] * r[1] + w[2] * r[2];
      },
      {z[kS], z[kD], z[kMu], z[kV]}, HS);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j <= i; ++j) {
      const int slot = intra_slot(node, i, j);
      if (slot >= 0) values[slot] += HS(i, j);
    }

  for (int stage = first_stage; stage <= last_stage; ++stage) {
    const std::array<double, 3>& wh = half_w[stage - first_stage];
    HessianMatrix<2> HV;  // (v, delta)
    hessian<2>(
        [&](const auto& y) -> ScalarOf<decltype(y)> {
          using T = ScalarOf<decltype(y)>;
          const auto r = nonlinear_rates<T>({T(z[kS]), T(z[kD]), T(z[kMu]), y[0], y[1]}, c, s_at, wheelbase);
          return wh[0] * r[0] + wh[1] * r[1] + wh[2] * r[2];
        },
        {z[kV], x[L.var(stage, kDelta)]}, HV);
    const bool right = stage < node;  // the right half of stage node-1
    values[right ? cross_v_delta_slot(node) : intra_slot(node, kDelta, kV)] += HV(1, 0);
    values[intra_slot(stage, kDelta, kDelta)] += HV(1, 1);
  }
}

bool PathFollowingNlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
                              Ipopt::Index, const Ipopt::Number* lambda_active, bool, Ipopt::Index, Ipopt::Index* iRow,
                              Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    std::copy(hess_rows_.begin(), hess_rows_.end(), iRow);
    std::copy(hess_cols_.begin(), hess_cols_.end(), jCol);
    return true;
  }
  update_curvature(x);
  std::fill(scratch_lambda_.begin(), scratch_lambda_.end(), 0.0);
  for (std::size_t r = 0; r < active_rows_.size(); ++r) scratch_lambda_[active_rows_[r]] = lambda_active[r];
  const double* lambda = scratch_lambda_.data();
  const OcpLayout& L = layout_;
  const int nnz = static_cast<int>(hess_rows_.size());
  for (int e = 0; e < nnz; ++e) values[e] = obj_factor * constant_hessian_[e];
  const double wheelbase = car_.wheelbase;
  const MpcWeights& w = weights_;

  // Node 0 is fixed apart from delta_0: only its (delta_0, delta_0) term is kept.
  for (int node = 0; node <= L.N + 1; ++node) add_node_rate_hessian(x, node, lambda, values);
  for (int k = 0; k <= L.N; ++k) {
    const double* lam = lambda + L.stage_row(k);

    // sigma q_lat a_lat^2 + lambda_U (a_lat^2 + a^2) over (v, delta, a).
    const double* z = x + L.var(k, 0);
    const double lam_u = lam[OcpLayout::kInputSetRow];
    HessianMatrix<3> HU;
    hessian<3>(
        [&](const auto& y) -> ScalarOf<decltype(y)> {
          return obj_factor * lateral_comfort_cost(y[0], y[1], w, wheelbase) +
                 lam_u * combined_accel_sq(y[0], y[1], y[2], wheelbase);
        },
        {z[kV], z[kDelta], z[kA]}, HU);
    values[intra_slot(k, kV, kV)] += HU(0, 0);
    values[intra_slot(k, kDelta, kV)] += HU(1, 0);
    values[intra_slot(k, kDelta, kDelta)] += HU(1, 1);
    values[intra_slot(k, kA, kA)] += HU(2, 2);

    // Road rows of x_{k+1} over (d, mu), when Ipopt sees them.
    if (!road_active_[k + 1]) continue;
    const double* zb = x + L.var(k + 1, 0);
    const double* lam_r = lam + OcpLayout::kRoadRow;
    const LaneWidths& lane = data_.lanes[k + 1];
    HessianMatrix<2> HR;
    hessian<2>(
        [&](const auto& y) -> ScalarOf<decltype(y)> {
          const auto g = road_constraints(y[0], y[1], car_, lane.left, lane.right);
          return lam_r[0] * g[0] + lam_r[1] * g[1] + lam_r[2] * g[2] + lam_r[3] * g[3];
        },
        {zb[kD], zb[kMu]}, HR);
    values[intra_slot(k + 1, kD, kD)] += HR(0, 0);
    values[intra_slot(k + 1, kMu, kD)] += HR(1, 0);
    values[intra_slot(k + 1, kMu, kMu)] += HR(1, 1);
  }

  const int t = L.N + 1;
  const double* zt = x + L.var(t, 0);
  int row = L.terminal_row();
  if (L.terminal_dd_rows > 0) {
    const double kmax = effective_dd_kmax(), a_max = accel_limit();
    const double l0 = lambda[row], l1 = lambda[row + 1];
    row += 2;
    HessianMatrix<2> HD;  // (d, v)
    hessian<2>(
        [&](const auto& y) -> ScalarOf<decltype(y)> {
          const auto g = dd_speed_rows(y[0], y[1], kmax, a_max);
          return l0 * g[0] + l1 * g[1];
        },
        {zt[kD], zt[kV]}, HD);
    values[intra_slot(t, kD, kD)] += HD(0, 0);
    values[intra_slot(t, kV, kD)] += HD(1, 0);
    values[intra_slot(t, kV, kV)] += HD(1, 1);
  }
  if (L.terminal_nn_rows > 0 && data_.terminal_mode == TerminalMode::network) {
    Eigen::Matrix3d HN;
    network_value(zt, nullptr, &HN);
    const int vars[3] = {kD, kMu, kV};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) values[intra_slot(t, vars[i], vars[j])] += lambda[row] * HN(i, j);
  }
  return true;
}

void PathFollowingNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  solver_return_ = status;
  objective_ = obj_value;
  std::copy(x, x + n, solution_.x.begin());
  std::copy(z_L, z_L + n, solution_.z_lower.begin());
  std::copy(z_U, z_U + n, solution_.z_upper.begin());
  std::fill(solution_.lambda.begin(), solution_.lambda.end(), 0.0);
  for (Ipopt::Index r = 0; r < m; ++r) solution_.lambda[active_rows_[r]] = lambda[r];
  solution_.has_duals = true;
  max_violation_ = violation(x);
}

}  // namespace advroad::mpc
