#include "mpc/sparse_ldlt.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace advroad::mpc {

namespace {

// A diagonal entry this much smaller than the node's largest coupling marks the node
// as delayed (see elimination_order).
constexpr double kDelayedDiagonal = 1e-8;

void check_pattern(int n, const int* row_start, const int* col_index, int base) {
  if (n <= 0) throw std::invalid_argument("sparse LDL^T: matrix size " + std::to_string(n) + " must be > 0");
  if (row_start[0] != base) throw std::invalid_argument("sparse LDL^T: row_start[0] must be the index base");
  for (int i = 0; i < n; ++i) {
    const int begin = row_start[i] - base, end = row_start[i + 1] - base;
    if (end < begin) throw std::invalid_argument("sparse LDL^T: row_start decreases at row " + std::to_string(i));
    bool has_diagonal = false;
    for (int p = begin; p < end; ++p) {
      const int j = col_index[p] - base;
      if (j < i || j >= n)
        throw std::invalid_argument("sparse LDL^T: entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                    ") is not in the upper triangle of a " + std::to_string(n) + " x " +
                                    std::to_string(n) + " matrix");
      has_diagonal = has_diagonal || j == i;
    }
    if (!has_diagonal) throw std::invalid_argument("sparse LDL^T: row " + std::to_string(i) + " has no diagonal entry");
  }
}

// The nodes whose diagonal is (close to) zero at `values` (none without values): those
// elimination_order delays.
void find_delayed_nodes(int n, const int* row_start, const int* col_index, int base, const double* values,
                        std::vector<char>& delayed, std::vector<double>& diagonal,
                        std::vector<double>& largest_coupling) {
  delayed.assign(n, 0);
  if (!values) return;
  diagonal.assign(n, 0.0);
  largest_coupling.assign(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int p = row_start[i] - base; p < row_start[i + 1] - base; ++p) {
      const int j = col_index[p] - base;
      const double value = std::abs(values[p]);
      if (j == i) {
        diagonal[i] = value;
        continue;
      }
      largest_coupling[i] = std::max(largest_coupling[i], value);
      largest_coupling[j] = std::max(largest_coupling[j], value);
    }
  for (int i = 0; i < n; ++i) delayed[i] = !(diagonal[i] > kDelayedDiagonal * largest_coupling[i]);
}

// The elimination order. Without pivoting, a node whose diagonal is (close to) zero
// must not be eliminated before a neighbour it is coupled to: its pivot would be zero.
// In a KKT matrix these are the constraint rows, and variables whose Hessian diagonal
// vanishes (here, at standstill, the terms proportional to v). Such "delayed" nodes
// are told apart by the values at analysis (as Pardiso's analysis uses them; Ipopt
// analyses again whenever a pivot had to be perturbed). The other nodes are ordered
// first, by AMD on the pattern they keep once the delayed nodes are eliminated (their
// own couplings plus a clique over the neighbours of each delayed node). A delayed
// node coupled (by a nonzero value) to such a node is placed right after the last of
// them: its pivot is then -J H^-1 J^T over them, negative for a constraint row. A
// delayed node coupled only to delayed nodes follows the last of those (its pivot is
// then -J D^-1 J^T over them, positive for a variable behind its constraint rows).
std::vector<int> elimination_order(int n, const int* row_start, const int* col_index, int base,
                                   const double* values, const std::vector<char>& delayed) {
  // Adjacency (both triangles, no diagonal) as CSR, with whether each coupling is
  // nonzero now.
  std::vector<int> adj_start(n + 1, 0);
  for (int i = 0; i < n; ++i)
    for (int p = row_start[i] - base; p < row_start[i + 1] - base; ++p) {
      const int j = col_index[p] - base;
      if (j == i) continue;
      ++adj_start[i + 1];
      ++adj_start[j + 1];
    }
  for (int i = 0; i < n; ++i) adj_start[i + 1] += adj_start[i];
  std::vector<int> adj(adj_start[n]), fill(adj_start.begin(), adj_start.end() - 1);
  std::vector<char> adj_nonzero(adj_start[n]);
  for (int i = 0; i < n; ++i)
    for (int p = row_start[i] - base; p < row_start[i + 1] - base; ++p) {
      const int j = col_index[p] - base;
      if (j == i) continue;
      const char nonzero = values ? values[p] != 0.0 : 1;
      adj_nonzero[fill[i]] = nonzero;
      adj[fill[i]++] = j;
      adj_nonzero[fill[j]] = nonzero;
      adj[fill[j]++] = i;
    }

  std::vector<int> kept, index_in_kept(n, -1);
  for (int i = 0; i < n; ++i)
    if (!delayed[i]) {
      index_in_kept[i] = static_cast<int>(kept.size());
      kept.push_back(i);
    }
  const int m = static_cast<int>(kept.size());

  // The kept nodes' pattern for AMD, complete (both triangles and the diagonal, no
  // duplicates): own couplings plus, through each delayed neighbour, its kept
  // neighbours.
  std::vector<int> position(n, -1);  // of the kept nodes
  std::vector<int> kept_in_order(m);
  if (m > 0) {
    std::vector<int> col_start{0}, rows, mark(m, -1);
    auto add = [&](int a, int b) {
      if (mark[b] != a) {
        mark[b] = a;
        rows.push_back(b);
      }
    };
    for (int a = 0; a < m; ++a) {
      const int i = kept[a];
      add(a, a);
      for (int p = adj_start[i]; p < adj_start[i + 1]; ++p) {
        const int j = adj[p];
        if (!delayed[j]) {
          add(a, index_in_kept[j]);
          continue;
        }
        for (int q = adj_start[j]; q < adj_start[j + 1]; ++q)
          if (!delayed[adj[q]]) add(a, index_in_kept[adj[q]]);
      }
      col_start.push_back(static_cast<int>(rows.size()));
    }
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern(m, m);
    pattern.resizeNonZeros(static_cast<Eigen::Index>(rows.size()));
    std::copy(col_start.begin(), col_start.end(), pattern.outerIndexPtr());
    std::copy(rows.begin(), rows.end(), pattern.innerIndexPtr());
    // Eigen's AMD through its public interface, on a self-adjoint view of the full
    // pattern (Upper | Lower): Eigen 3.4 turns that view into a matrix by copying each
    // column as it is, so AMD sees the rows of each column in the order built above. Any other route reorders
    // them (AMDOrdering on the plain matrix forms A + A^T, which sorts the rows; a view
    // of one triangle puts the column's own rows first), and AMD's tie-breaks follow
    // the row order: in a country dd-adaptive run at 2 s sorted rows changed 4,905 of
    // 4,958 orderings and the upper-triangle view 2,342, moving the closed loop (min
    // edge margin 0.456 -> 0.297 and 0.361 m, 2 s fallbacks 5 -> 0 and 14). This view
    // gives the same orderings (tests/mpc/test_sparse_ldlt.cpp checks it).
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
    Eigen::AMDOrdering<int>()(pattern.selfadjointView<Eigen::Upper | Eigen::Lower>(), amd);
    // As Eigen's own Cholesky uses it: the inverse gives each node its position.
    const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> position_of = amd.inverse();
    for (int a = 0; a < m; ++a) {
      position[kept[a]] = position_of.indices()[a];
      kept_in_order[position_of.indices()[a]] = kept[a];
    }
  }

  // Delayed nodes: behind the last kept node they are coupled to (level 0), else behind
  // the last level-0 node they are coupled to (level 1), else at the very end.
  std::vector<int> anchor(n, -1);
  for (int z = 0; z < n; ++z)
    if (delayed[z])
      for (int p = adj_start[z]; p < adj_start[z + 1]; ++p)
        if (adj_nonzero[p] && !delayed[adj[p]]) anchor[z] = std::max(anchor[z], position[adj[p]]);
  std::vector<int> level1_anchor(n, -1);
  for (int z = 0; z < n; ++z)
    if (delayed[z] && anchor[z] < 0)
      for (int p = adj_start[z]; p < adj_start[z + 1]; ++p)
        if (adj_nonzero[p] && delayed[adj[p]]) level1_anchor[z] = std::max(level1_anchor[z], anchor[adj[p]]);
  // Bucket the delayed nodes by slot: 2 * anchor (level 0) or 2 * anchor + 1 (level 1)
  // behind the kept node at that position; slot 2 m: the end.
  std::vector<int> slot_start(2 * m + 2, 0), slot_of(n, -1);
  for (int z = 0; z < n; ++z) {
    if (!delayed[z]) continue;
    slot_of[z] = anchor[z] >= 0 ? 2 * anchor[z] : level1_anchor[z] >= 0 ? 2 * level1_anchor[z] + 1 : 2 * m;
    ++slot_start[slot_of[z] + 1];
  }
  for (int k = 0; k <= 2 * m; ++k) slot_start[k + 1] += slot_start[k];
  std::vector<int> in_slot(slot_start.back()), next_in_slot(slot_start.begin(), slot_start.end() - 1);
  for (int z = 0; z < n; ++z)
    if (delayed[z]) in_slot[next_in_slot[slot_of[z]]++] = z;

  std::vector<int> new_of_old(n);
  int next = 0;
  auto place_slot = [&](int slot) {
    for (int k = slot_start[slot]; k < slot_start[slot + 1]; ++k) new_of_old[in_slot[k]] = next++;
  };
  for (int pos = 0; pos < m; ++pos) {
    new_of_old[kept_in_order[pos]] = next++;
    place_slot(2 * pos);
    place_slot(2 * pos + 1);
  }
  place_slot(2 * m);
  return new_of_old;
}

}  // namespace

bool SparseLdlt::same_pattern(const Analysis& a, int n, const int* row_start, const int* col_index, int base) {
  return a.base == base && a.n == n && std::equal(a.row_start.begin(), a.row_start.end(), row_start) &&
         static_cast<int>(a.col_index.size()) == row_start[n] - base &&
         std::equal(a.col_index.begin(), a.col_index.end(), col_index);
}

bool SparseLdlt::same_value_class(const Analysis& a, const double* values) const {
  if (a.delayed != delayed_) return false;
  const int nnz = static_cast<int>(a.nonzero.size());
  for (int p = 0; p < nnz; ++p)
    if (a.nonzero[p] != (values ? values[p] != 0.0 : 1)) return false;
  return true;
}

void SparseLdlt::analyze(int n, const int* row_start, const int* col_index, int base, const double* values) {
  // Ipopt analyses again at the start of every solve and after every perturbed pivot,
  // mostly a matrix that one of the last analyses already ordered: the analysis is a
  // function of the pattern, the delayed nodes and the exact zeros, so that one is this
  // one's.
  const bool current_pattern = same_pattern(a_, n, row_start, col_index, base);
  if (!current_pattern) check_pattern(n, row_start, col_index, base);  // a kept pattern was checked
  find_delayed_nodes(n, row_start, col_index, base, values, delayed_, diagonal_, largest_coupling_);
  if (current_pattern && same_value_class(a_, values)) return;  // the work arrays are a_'s
  std::size_t k = 0;
  while (k < kept_.size() &&
         !(same_pattern(kept_[k], n, row_start, col_index, base) && same_value_class(kept_[k], values)))
    ++k;
  if (k < kept_.size()) {
    std::swap(a_, kept_[k]);  // the current one becomes the most recent kept one
    std::rotate(kept_.begin(), kept_.begin() + static_cast<std::ptrdiff_t>(k),
                kept_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
  } else {
    if (a_.base >= 0) {
      if (static_cast<int>(kept_.size()) == kKeptAnalyses - 1) kept_.pop_back();
      kept_.insert(kept_.begin(), std::move(a_));
    }
    a_ = Analysis{};
    analyze_afresh(n, row_start, col_index, base, values);
  }
  n_ = n;
  size_work_arrays();
}

void SparseLdlt::size_work_arrays() {
  const int n = n_;
  c_value_.assign(a_.c_row.size(), 0.0);
  l_row_.resize(a_.l_start[n]);
  l_value_.resize(a_.l_start[n]);
  d_.assign(n, 0.0);
  y_.assign(n, 0.0);
  l_count_.assign(n, 0);
  work_.assign(n, 0.0);
}

void SparseLdlt::analyze_afresh(int n, const int* row_start, const int* col_index, int base, const double* values) {
  Analysis& a = a_;
  a.new_of_old = elimination_order(n, row_start, col_index, base, values, delayed_);
  const int nnz = row_start[n] - base;

  // The upper triangle of C = P A P^T by column: entry (i, j) of A lands in column
  // max(P i, P j) at row min(P i, P j).
  a.c_start.assign(n + 1, 0);
  for (int i = 0; i < n; ++i)
    for (int p = row_start[i] - base; p < row_start[i + 1] - base; ++p)
      ++a.c_start[std::max(a.new_of_old[i], a.new_of_old[col_index[p] - base]) + 1];
  for (int k = 0; k < n; ++k) a.c_start[k + 1] += a.c_start[k];
  std::vector<int> next(a.c_start.begin(), a.c_start.end() - 1);
  a.c_row.resize(nnz);
  a.c_slot_of_input.resize(nnz);
  for (int i = 0; i < n; ++i)
    for (int p = row_start[i] - base; p < row_start[i + 1] - base; ++p) {
      const int x = a.new_of_old[i], y = a.new_of_old[col_index[p] - base];
      const int slot = next[std::max(x, y)]++;
      a.c_row[slot] = std::min(x, y);
      a.c_slot_of_input[p] = slot;
    }

  // Elimination tree and column counts of L (Davis, LDL: ldl_symbolic).
  a.parent.assign(n, -1);
  std::vector<int> flag(n, -1), count(n, 0);
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    for (int p = a.c_start[k]; p < a.c_start[k + 1]; ++p)
      for (int i = a.c_row[p]; i < k && flag[i] != k; i = a.parent[i]) {
        if (a.parent[i] == -1) a.parent[i] = k;
        ++count[i];
        flag[i] = k;
      }
  }
  a.l_start.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) a.l_start[k + 1] = a.l_start[k] + count[k];

  // Row k of L's pattern in the order ldl_numeric visits it: the reach of column k's
  // entries in the elimination tree, topologically ordered. It depends on the structure
  // only, so factorize() reads it instead of walking the tree again.
  a.row_pattern_start.assign(n + 1, 0);
  a.row_pattern.resize(a.l_start[n]);
  std::fill(flag.begin(), flag.end(), -1);
  std::vector<int> stack(n), reach(n);
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag[k] = k;
    for (int p = a.c_start[k]; p < a.c_start[k + 1]; ++p) {
      int len = 0;
      for (int i = a.c_row[p]; flag[i] != k; i = a.parent[i]) {
        stack[len++] = i;
        flag[i] = k;
      }
      while (len > 0) reach[--top] = stack[--len];
    }
    std::copy(reach.begin() + top, reach.end(), a.row_pattern.begin() + a.row_pattern_start[k]);
    a.row_pattern_start[k + 1] = a.row_pattern_start[k] + (n - top);
  }

  // What it depends on, last: an analysis that threw is none.
  a.row_start.assign(row_start, row_start + n + 1);
  a.col_index.assign(col_index, col_index + nnz);
  a.delayed = delayed_;
  a.nonzero.resize(nnz);
  for (int p = 0; p < nnz; ++p) a.nonzero[p] = values ? values[p] != 0.0 : 1;
  a.n = n;
  a.base = base;
}

LdltInertia SparseLdlt::factorize(const double* values) {
  std::fill(c_value_.begin(), c_value_.end(), 0.0);
  for (std::size_t k = 0; k < a_.c_slot_of_input.size(); ++k) c_value_[a_.c_slot_of_input[k]] += values[k];

  LdltInertia inertia;
  const int n = n_;
  // Up-looking: row k of L from a sparse triangular solve over row k's pattern (the
  // reach of column k's entries in the elimination tree; Davis, LDL: ldl_numeric).
  for (int k = 0; k < n; ++k) {
    y_[k] = 0.0;
    l_count_[k] = 0;
    for (int p = a_.c_start[k]; p < a_.c_start[k + 1]; ++p) y_[a_.c_row[p]] += c_value_[p];
    double pivot = y_[k];
    double magnitude = std::abs(y_[k]);  // of the terms that make up the pivot
    y_[k] = 0.0;
    for (int q = a_.row_pattern_start[k]; q < a_.row_pattern_start[k + 1]; ++q) {
      const int i = a_.row_pattern[q];
      const double yi = y_[i];
      y_[i] = 0.0;
      const int begin = a_.l_start[i], end = begin + l_count_[i];
      for (int p = begin; p < end; ++p) y_[l_row_[p]] -= l_value_[p] * yi;
      const double l_ki = yi / d_[i];
      pivot -= l_ki * yi;
      magnitude += std::abs(l_ki * yi);
      l_row_[end] = k;
      l_value_[end] = l_ki;
      ++l_count_[i];
    }
    // A pivot lost to cancellation (or a structural zero) gets the threshold, with
    // its sign; an exact zero counts as positive.
    const double threshold = pivot_tolerance * std::max(magnitude, 1.0);
    if (!(std::abs(pivot) > threshold)) {
      pivot = std::signbit(pivot) ? -threshold : threshold;
      ++inertia.perturbed;
    }
    d_[k] = pivot;
    (pivot > 0 ? inertia.positive : inertia.negative) += 1;
  }
  return inertia;
}

void SparseLdlt::solve(double* rhs) const {
  const int n = n_;
  for (int i = 0; i < n; ++i) work_[a_.new_of_old[i]] = rhs[i];
  for (int j = 0; j < n; ++j) {
    const double xj = work_[j];
    for (int p = a_.l_start[j]; p < a_.l_start[j + 1]; ++p) work_[l_row_[p]] -= l_value_[p] * xj;
  }
  for (int j = 0; j < n; ++j) work_[j] /= d_[j];
  for (int j = n - 1; j >= 0; --j) {
    double xj = work_[j];
    for (int p = a_.l_start[j]; p < a_.l_start[j + 1]; ++p) xj -= l_value_[p] * work_[l_row_[p]];
    work_[j] = xj;
  }
  for (int i = 0; i < n; ++i) rhs[i] = work_[a_.new_of_old[i]];
}

}  // namespace advroad::mpc
