#include "mpc/nlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "mpc/path_limit_piece.hpp"
#include "mpc/stage_pieces.hpp"
#include "mpc/terminal_pieces.hpp"

namespace advroad::mpc {
namespace {

constexpr double kInf = kInfBound;

}  // namespace

PathFollowingNlp::PathFollowingNlp(int N, double ts, const VehicleParams& car, const MpcWeights& weights,
                                   std::vector<std::unique_ptr<OcpPiece>> terminal_constraints,
                                   std::shared_ptr<const SmoothTerminalFunction> network)
    : ts_(ts), car_(car), weights_(weights), network_(std::move(network)) {
  layout_.N = N;
  add_pieces(path_following_stage_pieces());
  std::vector<std::unique_ptr<OcpPiece>> terminal;
  terminal.push_back(make_terminal_cost_piece());
  for (auto& piece : terminal_constraints) terminal.push_back(std::move(piece));
  add_pieces(std::move(terminal));

  const int nodes = layout_.num_nodes();
  data_.speed_limit.assign(nodes, car.v_cap);
  data_.lanes.assign(nodes, LaneWidths{});
  curvature_.assign(nodes, CurvatureSample{});
  node_s_.assign(nodes, 0.0);
  build_structure();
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
  scratch_jac_.resize(jac_rows_.size());
  build_constant_hessian();
  update_active_rows();
  screen_path_limit_rows();
  screen_envelope_stop_rows();
}

// ---------------------------------------------------------------------------------
// Structure
// ---------------------------------------------------------------------------------

void PathFollowingNlp::add_pieces(std::vector<std::unique_ptr<OcpPiece>> pieces) {
  for (auto& piece : pieces) {
    Assembled a;
    a.piece = std::move(piece);
    pieces_.push_back(std::move(a));
  }
}

PieceContext PathFollowingNlp::context() const {
  PieceContext ctx;
  ctx.layout = &layout_;
  ctx.data = &data_;
  ctx.car = &car_;
  ctx.weights = &weights_;
  ctx.ts = ts_;
  ctx.curvature = curvature_.data();
  ctx.node_s = node_s_.data();
  ctx.accel_limit = accel_limit();
  ctx.network = network_.get();
  return ctx;
}

void PathFollowingNlp::build_structure() {
  OcpLayout& L = layout_;
  std::size_t scratch = 0;
  for (Assembled& a : pieces_) {
    const OcpPiece& p = *a.piece;
    a.instances = L.instances(p.kind());
    a.stage = p.kind() == PieceKind::stage;
    a.has_cost = p.has_cost();
    a.constant_hessian = p.constant_hessian();
    a.rows = p.rows();
    a.vars = static_cast<int>(p.variables().size());
    a.jac_entries = static_cast<int>(p.jacobian_entries().size());
    a.hess_entries = static_cast<int>(p.hessian_entries().size());
    a.first_row.assign(a.instances, 0);
    a.active.assign(*p.row_group() ? a.instances : 0, 1);
    scratch = std::max<std::size_t>(
        {scratch, static_cast<std::size_t>(a.instances) * static_cast<std::size_t>(std::max(a.jac_entries, a.vars))});
    PieceContext ctx;
    ctx.layout = &L;
    a.var_index.clear();
    for (int i = 0; i < a.instances; ++i)
      for (const VarRef& ref : p.variables()) {
        const int node = p.base_node(ctx, i) + ref.node;
        a.var_index.push_back(node >= 0 ? L.var(node, ref.local) : -1);
      }
  }
  scratch_piece_.assign(scratch, 0.0);
  scratch_costs_.assign(pieces_.size() * L.num_nodes(), 0.0);

  // Rows and Jacobian entries, stage by stage in the pieces' order, then the terminal
  // pieces'.
  L.stage_rows = L.terminal_rows = 0;
  for (const Assembled& a : pieces_) (a.piece->kind() == PieceKind::stage ? L.stage_rows : L.terminal_rows) += a.rows;
  jac_rows_.clear();
  jac_cols_.clear();
  int row = 0;
  auto place = [&](Assembled& a, int instance) {
    a.first_row[instance] = row;
    a.jac_index.resize(static_cast<std::size_t>(a.instances) * a.jac_entries, -1);
    const auto entries = a.piece->jacobian_entries();
    for (int e = 0; e < a.jac_entries; ++e) {
      const int col = a.var_index[instance * a.vars + entries[e].second];
      if (col < 0) continue;
      a.jac_index[instance * a.jac_entries + e] = static_cast<int>(jac_rows_.size());
      jac_rows_.push_back(row + entries[e].first);
      jac_cols_.push_back(col);
    }
    row += a.rows;
  };
  for (int k = 0; k <= L.N; ++k)
    for (Assembled& a : pieces_)
      if (a.piece->kind() == PieceKind::stage) place(a, k);
  for (Assembled& a : pieces_)
    if (a.piece->kind() == PieceKind::terminal) place(a, 0);

  // Hessian: the union of the pieces' entries (lower triangle, global indices), ordered
  // by the row's node, then within the node before the coupling to the previous node,
  // then by local index: the banded order the linear solver sees.
  auto node_of = [](int v) { return v / OcpLayout::kNodeVars; };
  auto local_of = [](int v) { return v % OcpLayout::kNodeVars; };
  auto key = [&](int r, int c) { return std::make_tuple(node_of(r), -node_of(c), local_of(r), local_of(c)); };
  std::map<std::tuple<int, int, int, int>, std::pair<int, int>> pattern;
  auto global_pair = [&](const Assembled& a, int instance, const std::pair<int, int>& e) {
    const int i = a.var_index[instance * a.vars + e.first], j = a.var_index[instance * a.vars + e.second];
    return std::make_pair(std::max(i, j), std::min(i, j));
  };
  for (const Assembled& a : pieces_) {
    const auto entries = a.piece->hessian_entries();
    for (int i = 0; i < a.instances; ++i)
      for (const auto& e : entries) {
        const auto [r, c] = global_pair(a, i, e);
        if (c >= 0) pattern[key(r, c)] = {r, c};
      }
  }
  hess_rows_.clear();
  hess_cols_.clear();
  std::map<std::pair<int, int>, int> slot_of;
  for (const auto& [k, rc] : pattern) {
    slot_of[rc] = static_cast<int>(hess_rows_.size());
    hess_rows_.push_back(rc.first);
    hess_cols_.push_back(rc.second);
  }
  for (Assembled& a : pieces_) {
    const auto entries = a.piece->hessian_entries();
    a.hess_slot.assign(static_cast<std::size_t>(a.instances) * a.hess_entries, -1);
    for (int i = 0; i < a.instances; ++i)
      for (int e = 0; e < a.hess_entries; ++e) {
        const auto rc = global_pair(a, i, entries[e]);
        if (rc.second >= 0) a.hess_slot[i * a.hess_entries + e] = slot_of.at(rc);
      }
  }
}

// The quadratic cost pieces have constant Hessians: differentiate them once (any point
// will do) and scale by the objective factor at every evaluation.
void PathFollowingNlp::build_constant_hessian() {
  constant_hessian_.assign(hess_rows_.size(), 0.0);
  const std::vector<double> x(layout_.num_vars(), 0.0);
  const PieceContext ctx = context();
  for (const Assembled& a : pieces_) {
    if (!a.piece->constant_hessian()) continue;
    const HessianSink sink(a.hess_slot.data(), a.hess_entries, constant_hessian_.data());
    a.piece->add_hessian(ctx, x.data(), 1.0, RowMultipliers(nullptr, a.first_row.data()), nullptr, sink);
  }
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

double PathFollowingNlp::accel_limit() const {
  return data_.accel_limit > 0.0 ? data_.accel_limit : car_.a_comb_max;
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
      x_l[b + kA] = std::max(accel_lower, -data_.brake_cap.max_brake(k));
      x_u[b + kA] = accel_upper;
    }
  }
  // The terminal set's bounds on x_{N+1} (TerminalSet::apply).
  const int t = L.var(L.N + 1, 0);
  for (int i = 0; i < 4; ++i) {
    x_l[t + i] = std::max(x_l[t + i], data_.terminal_lower[i]);
    x_u[t + i] = std::min(x_u[t + i], data_.terminal_upper[i]);
  }
  const PieceContext ctx = context();
  for (const Assembled& a : pieces_)
    for (int i = 0; i < a.instances; ++i) a.piece->bounds(ctx, i, g_l + a.first_row[i], g_u + a.first_row[i]);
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
  const PieceContext ctx = context();
  // Each piece's costs (one row of scratch_costs_ per piece), then summed node by node.
  const int nodes = layout_.num_nodes();
  for (std::size_t p = 0; p < pieces_.size(); ++p)
    if (pieces_[p].has_cost) pieces_[p].piece->all_costs(ctx, x, scratch_costs_.data() + p * nodes);
  double f = 0.0;
  for (int k = 0; k <= layout_.N; ++k) {
    double stage = 0.0;
    for (std::size_t p = 0; p < pieces_.size(); ++p)
      if (pieces_[p].stage && pieces_[p].has_cost) stage += scratch_costs_[p * nodes + k];
    f += stage;
  }
  double terminal = 0.0;
  for (std::size_t p = 0; p < pieces_.size(); ++p)
    if (!pieces_[p].stage && pieces_[p].has_cost) terminal += scratch_costs_[p * nodes];
  f += terminal;
  obj_value = f;
  return std::isfinite(f);
}

bool PathFollowingNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  const PieceContext ctx = context();
  std::fill(grad_f, grad_f + n, 0.0);
  double* g = scratch_piece_.data();
  for (const Assembled& a : pieces_) {
    if (!a.has_cost) continue;
    a.piece->all_cost_gradients(ctx, x, a.vars, g);
    const int n = a.instances * a.vars;
    for (int e = 0; e < n; ++e) {
      const int index = a.var_index[e];
      if (index >= 0) grad_f[index] += g[e];
    }
  }
  return true;
}

bool PathFollowingNlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) {
  full_constraints(x, scratch_g_.data());
  for (std::size_t r = 0; r < active_rows_.size(); ++r) g[r] = scratch_g_[active_rows_[r]];
  return true;
}

void PathFollowingNlp::full_constraints(const double* x, double* g) {
  update_curvature(x);
  const PieceContext ctx = context();
  for (const Assembled& a : pieces_)
    if (a.rows > 0) a.piece->all_residuals(ctx, x, a.first_row.data(), g);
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
  const PieceContext ctx = context();
  double* local = scratch_piece_.data();
  for (const Assembled& a : pieces_) {
    if (a.rows == 0) continue;
    a.piece->all_jacobians(ctx, x, a.jac_entries, local);
    const int n = a.instances * a.jac_entries;
    for (int e = 0; e < n; ++e)
      if (a.jac_index[e] >= 0) values[a.jac_index[e]] = local[e];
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
  const int nnz = static_cast<int>(hess_rows_.size());
  for (int e = 0; e < nnz; ++e) values[e] = obj_factor * constant_hessian_[e];
  const PieceContext ctx = context();
  for (const Assembled& a : pieces_) {
    if (a.constant_hessian) continue;
    const HessianSink sink(a.hess_slot.data(), a.hess_entries, values);
    // Screened-out instances have zero multipliers: nothing to add.
    a.piece->add_hessian(ctx, x, obj_factor, RowMultipliers(scratch_lambda_.data(), a.first_row.data()),
                         a.active.empty() ? nullptr : a.active.data(), sink);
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
