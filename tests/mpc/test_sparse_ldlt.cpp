// The sparse LDL^T behind the controller's Ipopt solves (src/mpc/sparse_ldlt.hpp):
// solutions against dense Eigen, inertia against the eigenvalues, KKT matrices whose
// zero diagonal needs the delayed ordering, degenerate input; the public AMD call
// against the one it replaced.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>
#include <stdexcept>
#include <vector>

#include "mpc/sparse_ldlt.hpp"

namespace advroad::mpc {
namespace {

// A symmetric matrix as the upper-triangle CSR (0-based) the solver takes.
struct UpperCsr {
  int n = 0;
  std::vector<int> row_start, col;
  std::vector<double> value;
};

UpperCsr upper_csr(const Eigen::MatrixXd& a) {
  UpperCsr m;
  m.n = static_cast<int>(a.rows());
  m.row_start.push_back(0);
  for (int i = 0; i < m.n; ++i) {
    for (int j = i; j < m.n; ++j)
      if (j == i || a(i, j) != 0.0) {  // every diagonal entry is stored, zero or not
        m.col.push_back(j);
        m.value.push_back(a(i, j));
      }
    m.row_start.push_back(static_cast<int>(m.col.size()));
  }
  return m;
}

struct Factored {
  LdltInertia inertia;
  Eigen::VectorXd x;
};

Factored factor_and_solve(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, bool use_values = true) {
  const UpperCsr m = upper_csr(a);
  SparseLdlt ldlt;
  ldlt.analyze(m.n, m.row_start.data(), m.col.data(), 0, use_values ? m.value.data() : nullptr);
  Factored out;
  out.inertia = ldlt.factorize(m.value.data());
  out.x = b;
  ldlt.solve(out.x.data());
  return out;
}

// [H J^T; J 0]: a stage-wise KKT matrix like the controller's, H positive definite
// and banded, J with an identity block (x_{k+1}) and a coupling to x_k.
Eigen::MatrixXd kkt_matrix(int stages, int states, std::mt19937& rng, bool zero_hessian_entry = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nx = stages * states, nc = (stages - 1) * states;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(nx + nc, nx + nc);
  for (int i = 0; i < nx; ++i) {
    k(i, i) = 2.0 + u(rng);
    if (i + 1 < nx && (i + 1) % states != 0) k(i, i + 1) = k(i + 1, i) = 0.3 * u(rng);
  }
  if (zero_hessian_entry) k(states + 1, states + 1) = 0.0;  // e.g. a term proportional to v at v = 0
  for (int s = 0; s + 1 < stages; ++s)
    for (int r = 0; r < states; ++r) {
      const int row = nx + s * states + r;
      k(row, (s + 1) * states + r) = k((s + 1) * states + r, row) = 1.0;
      for (int c = 0; c < states; ++c) {
        const double value = c == r ? -1.0 : 0.2 * u(rng);
        k(row, s * states + c) = k(s * states + c, row) = value;
      }
    }
  return k;
}

// A symmetric banded matrix: diagonal(i) on the diagonal, couplings scale * U(-1, 1)
// at the given offsets above it (and mirrored below).
template <typename Diagonal>
Eigen::MatrixXd banded_matrix(int n, Diagonal diagonal, std::initializer_list<int> offsets, double scale,
                              std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    a(i, i) = diagonal(i);
    for (int offset : offsets)
      if (i + offset < n) a(i, i + offset) = a(i + offset, i) = scale * u(rng);
  }
  return a;
}

int negative_eigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
  return static_cast<int>((ev.array() < 0).count());
}

TEST(SparseLdlt, SolvesAPositiveDefiniteSystem) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 60;
  const Eigen::MatrixXd a = banded_matrix(n, [](int) { return 4.0; }, {1, 7}, 1.0, rng);
  const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  const Factored f = factor_and_solve(a, b);
  EXPECT_EQ(f.inertia.positive, n);
  EXPECT_EQ(f.inertia.negative, 0);
  EXPECT_EQ(f.inertia.perturbed, 0);
  EXPECT_LT((a * f.x - b).norm(), 1e-12 * b.norm());
}

TEST(SparseLdlt, EliminatesAnArrowMatrixsHubLast) {
  // Node 0 is coupled to every other node. Eliminated first it would fill L
  // completely (n (n - 1) / 2 entries); the fill-reducing order takes it last.
  const int n = 50;
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) * 4.0;
  for (int i = 1; i < n; ++i) a(0, i) = a(i, 0) = 0.1;
  const UpperCsr m = upper_csr(a);
  SparseLdlt ldlt;
  ldlt.analyze(m.n, m.row_start.data(), m.col.data(), 0, m.value.data());
  EXPECT_EQ(ldlt.nonzeros_in_factor(), n - 1);
}

TEST(SparseLdlt, GivesTheInertiaOfAnIndefiniteMatrix) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 40;
  const Eigen::MatrixXd a =
      banded_matrix(n, [&](int i) { return (i % 3 == 0 ? -1.0 : 1.0) * (2.0 + u(rng)); }, {1, 5}, 0.8, rng);
  const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  const Factored f = factor_and_solve(a, b);
  EXPECT_EQ(f.inertia.negative, negative_eigenvalues(a));
  EXPECT_EQ(f.inertia.positive + f.inertia.negative, n);
  EXPECT_EQ(f.inertia.perturbed, 0);
  EXPECT_LT((a * f.x - b).norm(), 1e-10 * b.norm());
}

TEST(SparseLdlt, FactorisesAKktMatrixWithoutPerturbingAPivot) {
  std::mt19937 rng(3);
  const int stages = 12, states = 5;
  const Eigen::MatrixXd k = kkt_matrix(stages, states, rng);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(k.rows(), -1.0, 1.0);
  const Factored f = factor_and_solve(k, b);
  // The constraint rows' pivots are the negative ones: (n_x, n_c) is the KKT inertia.
  EXPECT_EQ(f.inertia.negative, (stages - 1) * states);
  EXPECT_EQ(f.inertia.negative, negative_eigenvalues(k));
  EXPECT_EQ(f.inertia.perturbed, 0);
  EXPECT_LT((k * f.x - b).norm(), 1e-10 * b.norm());
}

TEST(SparseLdlt, OrdersAVariableWithAZeroHessianDiagonalBehindItsConstraints) {
  std::mt19937 rng(4);
  const int stages = 10, states = 4;
  const Eigen::MatrixXd k = kkt_matrix(stages, states, rng, /*zero_hessian_entry=*/true);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(k.rows(), 1.0, 2.0);
  const Factored f = factor_and_solve(k, b);
  EXPECT_EQ(f.inertia.negative, negative_eigenvalues(k));
  EXPECT_EQ(f.inertia.perturbed, 0);
  EXPECT_LT((k * f.x - b).norm(), 1e-10 * b.norm());
}

TEST(SparseLdlt, WithoutTheValuesAZeroDiagonalIsPerturbedNotDividedBy) {
  // Row 2 is a constraint on variable 0 alone: the node of least degree, so AMD, blind
  // to its zero diagonal, eliminates it first.
  Eigen::Matrix4d k;
  k << 2.0, 0.5, 1.0, 0.3,  //
      0.5, 3.0, 0.0, 0.4,   //
      1.0, 0.0, 0.0, 0.0,   //
      0.3, 0.4, 0.0, 2.0;
  const Eigen::Vector4d b(1.0, 2.0, 3.0, 4.0);
  const Factored blind = factor_and_solve(k, b, /*use_values=*/false);
  EXPECT_EQ(blind.inertia.perturbed, 1);
  EXPECT_TRUE(blind.x.allFinite());
  // With the values the row is delayed behind variable 0: nothing is perturbed and the
  // answer is exact.
  const Factored f = factor_and_solve(k, b);
  EXPECT_EQ(f.inertia.perturbed, 0);
  EXPECT_EQ(f.inertia.negative, 1);
  EXPECT_LT((k * f.x - b).norm(), 1e-12);
}

TEST(SparseLdlt, ASingularMatrixGivesPerturbedPivotsAndFiniteNumbers) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
  a(0, 0) = 1.0;
  a(1, 1) = 2.0;
  a(0, 1) = a(1, 0) = 0.5;
  a(3, 3) = 1.0;  // row 2 is all zero
  const Factored f = factor_and_solve(a, Eigen::Vector4d(1.0, 1.0, 0.0, 1.0));
  EXPECT_EQ(f.inertia.perturbed, 1);
  EXPECT_EQ(f.inertia.positive + f.inertia.negative, 4);
  EXPECT_TRUE(f.x.allFinite());
  EXPECT_NEAR(f.x(3), 1.0, 1e-12);
}

TEST(SparseLdlt, RefactorisesNewValuesOnTheAnalysedPattern) {
  std::mt19937 rng(5);
  const Eigen::MatrixXd k1 = kkt_matrix(6, 3, rng);
  Eigen::MatrixXd k2 = k1;
  for (int i = 0; i < 18; ++i) k2(i, i) += 1.5;
  const UpperCsr m1 = upper_csr(k1), m2 = upper_csr(k2);
  ASSERT_EQ(m1.col, m2.col);
  SparseLdlt ldlt;
  ldlt.analyze(m1.n, m1.row_start.data(), m1.col.data(), 0, m1.value.data());
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(k1.rows());
  for (const auto* pair : {&m1, &m2}) {
    const Eigen::MatrixXd& k = pair == &m1 ? k1 : k2;
    ldlt.factorize(pair->value.data());
    Eigen::VectorXd x = b;
    ldlt.solve(x.data());
    EXPECT_LT((k * x - b).norm(), 1e-10 * b.norm());
  }
}

// analyze() keeps its analysis for the same pattern with the same delayed nodes and
// exact zeros: one solver analysing a sequence of matrices (the same one again, new
// values, a delayed node more, a zero coupling, another pattern) gives the bits of a
// fresh solver for each.
TEST(SparseLdlt, AReusedAnalysisGivesTheBitsOfAFreshOne) {
  std::mt19937 rng(6);
  const Eigen::MatrixXd k1 = kkt_matrix(8, 4, rng);
  Eigen::MatrixXd k2 = k1;  // new values, same delayed nodes
  for (int i = 0; i < 32; ++i) k2(i, i) += 0.7;
  Eigen::MatrixXd k3 = k2;  // a Hessian diagonal that vanishes: one more delayed node
  k3(5, 5) = 0.0;
  const UpperCsr m1 = upper_csr(k1);
  UpperCsr m4 = upper_csr(k2);
  for (int p = m4.row_start[0]; p < m4.row_start[1]; ++p)
    if (m4.col[p] != 0) {
      m4.value[p] = 0.0;
      break;
    }
  const UpperCsr m5 = upper_csr(kkt_matrix(6, 4, rng));  // another pattern
  const std::vector<UpperCsr> sequence = {m1, m1, upper_csr(k2), upper_csr(k3), m4, m5, m1};
  SparseLdlt reused;
  for (const UpperCsr& m : sequence) {
    SparseLdlt fresh;
    for (SparseLdlt* ldlt : {&reused, &fresh}) ldlt->analyze(m.n, m.row_start.data(), m.col.data(), 0, m.value.data());
    const LdltInertia a = reused.factorize(m.value.data()), b = fresh.factorize(m.value.data());
    EXPECT_EQ(a.positive, b.positive);
    EXPECT_EQ(a.negative, b.negative);
    EXPECT_EQ(a.perturbed, b.perturbed);
    ASSERT_EQ(reused.nonzeros_in_factor(), fresh.nonzeros_in_factor());
    std::vector<double> x(m.n), y(m.n);
    for (int i = 0; i < m.n; ++i) x[i] = y[i] = std::sin(1.0 + i);
    reused.solve(x.data());
    fresh.solve(y.data());
    EXPECT_EQ(x, y);  // bit for bit
  }
}

TEST(SparseLdlt, TakesOneBasedIndices) {
  Eigen::MatrixXd a(2, 2);
  a << 4.0, 1.0, 1.0, 3.0;
  const std::vector<int> row_start = {1, 3, 4}, col = {1, 2, 2};
  const std::vector<double> value = {4.0, 1.0, 3.0};
  SparseLdlt ldlt;
  ldlt.analyze(2, row_start.data(), col.data(), 1, value.data());
  ldlt.factorize(value.data());
  Eigen::Vector2d x(1.0, 2.0);
  ldlt.solve(x.data());
  EXPECT_LT((a * x - Eigen::Vector2d(1.0, 2.0)).norm(), 1e-14);
}

TEST(SparseLdlt, RejectsAPatternItCannotFactorise) {
  SparseLdlt ldlt;
  const std::vector<int> no_diagonal_start = {0, 1, 2}, no_diagonal_col = {1, 1};  // row 0 lacks (0, 0)
  EXPECT_THROW(ldlt.analyze(2, no_diagonal_start.data(), no_diagonal_col.data(), 0), std::invalid_argument);
  const std::vector<int> lower_start = {0, 1, 3}, lower_col = {0, 0, 1};  // (1, 0) is below the diagonal
  EXPECT_THROW(ldlt.analyze(2, lower_start.data(), lower_col.data(), 0), std::invalid_argument);
  const std::vector<int> empty = {0};
  EXPECT_THROW(ldlt.analyze(0, empty.data(), empty.data(), 0), std::invalid_argument);
}

// Random symmetric matrices of the KKT kind, 300 of them: random sizes and patterns,
// a random share of zero diagonal entries (constraint rows, vanishing Hessian
// entries), random magnitudes over eight decades. Whatever the input, the solver must
// return finite numbers and an inertia that adds up. When it perturbed no pivot, the
// inertia must be the matrix's, and the factorisation must serve Ipopt, which refines
// each solution against the true matrix: a few refinement steps reach the accuracy
// the matrix's condition allows. (Without pivoting, element growth can cost digits
// in the first solve; that is what the refinement is for.)
TEST(SparseLdlt, RandomKktLikeMatricesGiveTheirInertiaOrSayTheyPerturbed) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0), unit(0.0, 1.0);
  int exact = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + static_cast<int>(unit(rng) * 40);
    const double density = 0.05 + 0.3 * unit(rng), zero_share = 0.6 * unit(rng);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      a(i, i) = unit(rng) < zero_share ? 0.0 : u(rng) * std::pow(10.0, 4.0 * u(rng));
      for (int j = i + 1; j < n; ++j)
        if (unit(rng) < density) a(i, j) = a(j, i) = u(rng) * std::pow(10.0, 2.0 * u(rng));
    }
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
    const UpperCsr m = upper_csr(a);
    SparseLdlt ldlt;
    ldlt.analyze(m.n, m.row_start.data(), m.col.data(), 0, m.value.data());
    const LdltInertia inertia = ldlt.factorize(m.value.data());
    Eigen::VectorXd x = b;
    ldlt.solve(x.data());
    ASSERT_EQ(inertia.positive + inertia.negative, n) << "trial " << trial;
    ASSERT_TRUE(x.allFinite()) << "trial " << trial;
    if (inertia.perturbed > 0) continue;
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues();
    const double condition = ev.cwiseAbs().maxCoeff() / ev.cwiseAbs().minCoeff();
    if (!(condition < 1e8)) continue;  // numerically singular: no exact answer to check
    ++exact;
    EXPECT_EQ(inertia.negative, static_cast<int>((ev.array() < 0).count())) << "trial " << trial;
    for (int step = 0; step < 3; ++step) {
      Eigen::VectorXd correction = b - a * x;
      ldlt.solve(correction.data());
      x += correction;
    }
    EXPECT_LT((a * x - b).norm(), 1e-14 * condition * (a.norm() * x.norm() + b.norm())) << "trial " << trial;
  }
  EXPECT_GT(exact, 100);  // most trials are checked in full
}

// sparse_ldlt.cpp orders through AMDOrdering on an Upper | Lower view because that view
// hands AMD the pattern exactly as built (rows of a column unsorted). The closed loop's
// fallbacks depend on AMD's tie-breaks, so the orders must be those of the direct call
// (Eigen::internal::minimum_degree_ordering, used before): a reference here only.
TEST(SparseLdlt, PublicAmdCallOrdersUnsortedPatternsLikeTheInternalOne) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 20 + static_cast<int>(rng() % 200);
    std::vector<std::vector<int>> columns(m);
    for (int i = 0; i < m; ++i) columns[i].push_back(i);
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < 4; ++k) {
        const int j = std::min(m - 1, i + 1 + static_cast<int>(rng() % 12));
        if (j == i || std::find(columns[i].begin(), columns[i].end(), j) != columns[i].end()) continue;
        columns[i].push_back(j);
        columns[j].push_back(i);
      }
    for (auto& c : columns) std::shuffle(c.begin(), c.end(), rng);
    auto pattern = [&] {
      Eigen::SparseMatrix<double, Eigen::ColMajor, int> p(m, m);
      std::vector<int> starts{0}, rows;
      for (const auto& c : columns) {
        rows.insert(rows.end(), c.begin(), c.end());
        starts.push_back(static_cast<int>(rows.size()));
      }
      p.resizeNonZeros(static_cast<Eigen::Index>(rows.size()));
      std::copy(starts.begin(), starts.end(), p.outerIndexPtr());
      std::copy(rows.begin(), rows.end(), p.innerIndexPtr());
      std::fill_n(p.valuePtr(), rows.size(), 1.0);
      return p;
    };
    auto direct = pattern(), viewed = pattern();
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> reference, order;
    Eigen::internal::minimum_degree_ordering(direct, reference);
    Eigen::AMDOrdering<int>()(viewed.selfadjointView<Eigen::Upper | Eigen::Lower>(), order);
    ASSERT_TRUE(order.indices() == reference.indices()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace advroad::mpc
