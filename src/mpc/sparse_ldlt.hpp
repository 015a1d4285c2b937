#pragma once
// Sparse LDL^T factorisation of a symmetric, possibly indefinite matrix, with its
// inertia: the linear solver of the MPC's interior-point steps.
//
// Why our own: MUMPS, the only sparse indefinite solver Debian's Ipopt can use, spends
// most of its time in per-call overhead on matrices this small (the N = 40 KKT system
// is 495 x 495, about 4,000 nonzeros in L): 0.5 ms per factorisation, 60 % of a
// closed loop's CPU. An up-looking LDL^T (the algorithm of T. Davis's LDL) over a
// fill-reducing ordering (Eigen's AMD), with the structure analysed once, does the
// same work without the overhead.
//
// No dynamic pivoting: a pivot smaller than pivot_tolerance times the largest diagonal
// magnitude is replaced by that threshold with the pivot's sign (static pivoting, as
// Pardiso does) and counted, so the caller can tell. Ipopt, the caller here, refines
// every solution against the unperturbed system and raises its own regularisation
// when the refinement does not converge. The inertia is read from D (Sylvester's law
// of inertia: P A P^T = L D L^T has the inertia of D).
#include <cstdint>
#include <vector>

namespace advroad::mpc {

struct LdltInertia {
  int positive = 0;
  int negative = 0;
  int perturbed = 0;  // pivots replaced by +-threshold
};

class SparseLdlt {
 public:
  // The pattern: row i of the upper triangle (columns >= i) is
  // col_index[row_start[i] .. row_start[i + 1]), indices `base`-based (1 for Fortran).
  // Every diagonal entry must be present. Throws std::invalid_argument otherwise.
  // `values` (optional, in pattern order) tell which diagonal entries are zero: those
  // nodes are ordered after their neighbours (see elimination_order in the .cpp).
  // An analysis of the same pattern with the same delayed nodes and the same exact
  // zeros as one of the last few is that one: nothing is redone.
  void analyze(int n, const int* row_start, const int* col_index, int base, const double* values = nullptr);

  // Factorises the matrix whose values come in the order of the analysed pattern.
  LdltInertia factorize(const double* values);

  // Solves A x = b in place for one right-hand side.
  void solve(double* rhs) const;

  int size() const { return n_; }
  int nonzeros_in_factor() const { return a_.l_start.empty() ? 0 : a_.l_start.back(); }
  double pivot_tolerance = 1e-14;

 private:
  // One analysis: what it depends on (the pattern; of the values only which nodes are
  // delayed and which entries are exactly zero) and what it gives.
  struct Analysis {
    int n = 0, base = -1;  // base -1: none
    std::vector<int> row_start, col_index;
    std::vector<char> delayed, nonzero;
    std::vector<int> new_of_old;       // permutation: row i of A is row new_of_old[i] of P A P^T
    std::vector<int> c_start;          // upper triangle of P A P^T, by column (CSC), diagonal last
    std::vector<int> c_row;
    std::vector<int> c_slot_of_input;  // input value k goes to C's slot c_slot_of_input[k]
    std::vector<int> parent;           // elimination tree
    std::vector<int> l_start;          // L (strictly lower, CSC), column sizes from the analysis
    std::vector<int> row_pattern_start, row_pattern;  // per row of L, its columns in elimination order
  };
  // Ipopt's KKT matrices alternate between a few delayed sets (a Hessian diagonal at
  // the threshold, the re-analysis after a perturbed pivot): this many analyses are kept.
  static constexpr int kKeptAnalyses = 4;

  static bool same_pattern(const Analysis& a, int n, const int* row_start, const int* col_index, int base);
  bool same_value_class(const Analysis& a, const double* values) const;  // against delayed_
  void analyze_afresh(int n, const int* row_start, const int* col_index, int base, const double* values);
  void size_work_arrays();

  int n_ = 0;
  Analysis a_;                  // the current one
  std::vector<Analysis> kept_;  // earlier ones, the most recent first
  std::vector<char> delayed_;   // of the matrix being analysed
  std::vector<double> diagonal_, largest_coupling_;  // find_delayed_nodes' work arrays
  std::vector<double> c_value_;
  std::vector<int> l_row_;
  std::vector<double> l_value_;
  std::vector<double> d_;
  // Work arrays of factorize(), kept to avoid allocation per call.
  std::vector<double> y_;
  std::vector<int> l_count_;
  mutable std::vector<double> work_;
};

}  // namespace advroad::mpc
