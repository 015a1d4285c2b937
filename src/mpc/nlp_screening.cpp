#include "mpc/nlp.hpp"

// Row screening of PathFollowingNlp: which pieces' rows are in Ipopt's problem. The
// road rows far inside the lane and the path-limit rows beyond the plan's reach are
// left out, and put back when a solve's point comes near them.
#include <algorithm>
#include <array>
#include <string_view>

#include "model/road_constraint.hpp"
#include "mpc/envelope_stop_piece.hpp"
#include "mpc/path_limit_piece.hpp"
#include "mpc/stage_pieces.hpp"

namespace advroad::mpc {

void PathFollowingNlp::update_active_rows() {
  const OcpLayout& L = layout_;
  std::vector<char> row_on(L.num_rows(), 1);
  for (const Assembled& a : pieces_)
    for (int i = 0; i < static_cast<int>(a.active.size()); ++i)
      if (!a.active[i]) std::fill_n(row_on.begin() + a.first_row[i], a.rows, 0);
  active_rows_.clear();
  full_to_active_.assign(L.num_rows(), -1);
  for (int row = 0; row < L.num_rows(); ++row) {
    if (!row_on[row]) continue;
    full_to_active_[row] = static_cast<int>(active_rows_.size());
    active_rows_.push_back(row);
  }
  active_jac_.clear();
  for (std::size_t e = 0; e < jac_rows_.size(); ++e)
    if (full_to_active_[jac_rows_[e]] >= 0) active_jac_.push_back(static_cast<int>(e));
}

PathFollowingNlp::RowOwner PathFollowingNlp::row_owner(int row) const {
  for (int p = 0; p < num_pieces(); ++p) {
    const Assembled& a = pieces_[p];
    for (int i = 0; i < a.instances; ++i)
      if (row >= a.first_row[i] && row < a.first_row[i] + a.rows) return {p, i, row - a.first_row[i]};
  }
  return {};
}

// Sets the instances of the group's pieces to keep(instance); whether anything changed.
template <class Keep>
bool PathFollowingNlp::set_group(const char* group, const Keep& keep) {
  bool changed = false;
  for (Assembled& a : pieces_) {
    if (a.active.empty() || std::string_view(a.piece->row_group()) != group) continue;
    for (int i = 0; i < a.instances; ++i) {
      const char on = keep(i, a.active[i]);
      changed |= on != a.active[i];
      a.active[i] = on;
    }
  }
  if (changed) update_active_rows();
  return changed;
}

int PathFollowingNlp::active_road_nodes() const {
  for (const Assembled& a : pieces_)
    if (std::string_view(a.piece->row_group()) == kRoadGroup)
      return static_cast<int>(std::count(a.active.begin(), a.active.end(), 1));
  return 0;
}

// A row is left out where it cannot be active, and also where the terminal bound on s
// implies it: s does not decrease along a plan (v_k >= 0 and ds/dt = v cos(mu) /
// (1 - d kappa)), so s_{k+1} <= s_{N+1} <= terminal bound <= limit. That is every node
// after the worst-case leader has come to rest (the limit is then its stopping point,
// dd-envelope's stop_by). At a stop those rows would all be active together with the
// terminal bound, at every resting node, and Ipopt stalls on such nearly parallel
// active rows (docs/design/guarantee.md). The acceptance check still evaluates every row.
bool PathFollowingNlp::screen_path_limit_rows() {
  const PathLimit& limit = data_.path_limit;
  const bool any = limit.active();
  const double a = accel_limit();
  const double terminal_s = data_.terminal_upper[kS];
  return set_group(kPathLimitGroup, [&](int k, char) {
    const double t = (k + 1) * ts_;
    const double at = limit.at(t);
    return any && at < reachable_s(data_.x0.s, data_.x0.v, a, t) && at < terminal_s;
  });
}

// Row k constrains node k + 1, whose v is at most its speed bound and whose s is at
// most the horizon's reach: where v_max^2 - 2 b (stop_by - s_max) <= e_0 the row holds
// for every point within the bounds.
bool PathFollowingNlp::screen_envelope_stop_rows() {
  const SolveData& d = data_;
  const double excess = envelope_stop_excess(d);
  const double a = accel_limit();
  return set_group(kEnvelopeStopGroup, [&](int k, char) {
    if (!(excess < kInfBound) || k + 1 > layout_.N) return false;
    const double s_max = reachable_s(d.x0.s, d.x0.v, a, (k + 1) * ts_);
    const double v_max = d.speed_limit[k + 1];
    return v_max * v_max - 2.0 * d.stop_line_brake * (d.stop_line_s - s_max) > excess;
  });
}

int PathFollowingNlp::active_path_limit_nodes() const {
  for (const Assembled& a : pieces_)
    if (std::string_view(a.piece->row_group()) == kPathLimitGroup)
      return static_cast<int>(std::count(a.active.begin(), a.active.end(), 1));
  return 0;
}

double PathFollowingNlp::road_margin(const double* x, int node) const {
  const LaneWidths& lane = data_.lanes[node];
  const double* z = x + layout_.var(node, 0);
  const std::array<double, 4> g = road_constraints(z[kD], z[kMu], car_, lane.left, lane.right);
  return -*std::max_element(g.begin(), g.end());
}

// The road rows of stage k constrain node k + 1.
bool PathFollowingNlp::screen_road_rows(const double* x, double margin) {
  return set_group(kRoadGroup, [&](int k, char) { return margin <= 0.0 || road_margin(x, k + 1) < margin; });
}

int PathFollowingNlp::activate_violated_road_rows(const double* x, double min_margin) {
  const int nodes = layout_.num_nodes();
  std::vector<char> on(nodes, 1);  // per node: road rows in the NLP
  for (const Assembled& a : pieces_)
    if (std::string_view(a.piece->row_group()) == kRoadGroup)
      for (int k = 1; k < nodes; ++k) on[k] = a.active[k - 1];
  int added = 0;
  for (int k = 1; k < nodes; ++k) {
    if (on[k] || road_margin(x, k) >= min_margin) continue;
    // The neighbours too: the solution moves smoothly along the horizon.
    for (int j = std::max(1, k - 2); j <= std::min(nodes - 1, k + 2); ++j) {
      added += !on[j];
      on[j] = 1;
    }
  }
  if (added > 0) set_group(kRoadGroup, [&](int k, char) { return on[k + 1]; });
  return added;
}

}  // namespace advroad::mpc
