// mpc.linear_solver ldlt: Ipopt's Pardiso interface reaches advroad's sparse LDL^T
// (src/mpc/ipopt_interposition.hpp), the start-up check sees that it does, and Ipopt
// solves with it what it solves with MUMPS, nonconvex problems (inertia correction)
// included. The check's other answer (not in effect) is exercised for real in
// test_ipopt_unbound.cpp.
#include <gtest/gtest.h>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include <array>
#include <string>

#include "mpc/ipopt_interposition.hpp"

namespace advroad {
namespace {

// Hock-Schittkowski 71: min x1 x4 (x1 + x2 + x3) + x3 s.t. x1 x2 x3 x4 >= 25,
// sum x_i^2 = 40, 1 <= x <= 5. Nonconvex: its Lagrangian Hessian is indefinite.
class Hs071 final : public Ipopt::TNLP {
 public:
  std::array<double, 4> x_opt{};
  double f_opt = 0.0;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = 4;
    m = 2;
    nnz_jac = 8;
    nnz_h = 10;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (int i = 0; i < 4; ++i) {
      x_l[i] = 1.0;
      x_u[i] = 5.0;
    }
    g_l[0] = 25.0;
    g_u[0] = 2e19;
    g_l[1] = g_u[1] = 40.0;
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    x[0] = 1.0;
    x[1] = 5.0;
    x[2] = 5.0;
    x[3] = 1.0;
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    g[0] = x[0] * x[3] + x[3] * (x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1.0;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* v) override {
    if (v == nullptr) {
      for (int k = 0; k < 8; ++k) {
        row[k] = k / 4;
        col[k] = k % 4;
      }
      return true;
    }
    v[0] = x[1] * x[2] * x[3];
    v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3];
    v[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) v[4 + i] = 2.0 * x[i];
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number s, Ipopt::Index, const Ipopt::Number* l,
              bool, Ipopt::Index, Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* v) override {
    if (v == nullptr) {  // lower triangle, row by row
      int k = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j <= i; ++j) {
          row[k] = i;
          col[k] = j;
          ++k;
        }
      return true;
    }
    v[0] = s * 2.0 * x[3] + l[1] * 2.0;                                  // (0,0)
    v[1] = s * x[3] + l[0] * x[2] * x[3];                                 // (1,0)
    v[2] = l[1] * 2.0;                                                    // (1,1)
    v[3] = s * x[3] + l[0] * x[1] * x[3];                                 // (2,0)
    v[4] = l[0] * x[0] * x[3];                                            // (2,1)
    v[5] = l[1] * 2.0;                                                    // (2,2)
    v[6] = s * (2.0 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];           // (3,0)
    v[7] = s * x[0] + l[0] * x[0] * x[2];                                 // (3,1)
    v[8] = s * x[0] + l[0] * x[0] * x[1];                                 // (3,2)
    v[9] = l[1] * 2.0;                                                    // (3,3)
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number f, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    for (int i = 0; i < 4; ++i) x_opt[i] = x[i];
    f_opt = f;
  }
};

struct Outcome {
  LinearSolver in_effect;
  Ipopt::ApplicationReturnStatus status;
  std::array<double, 4> x;
  double f;
  long ldlt_factorisations;  // during the solve
};

Outcome solve_hs071(LinearSolver choice) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-10);
  const LinearSolver in_effect = mpc::apply_linear_solver(*app, choice);
  EXPECT_EQ(app->Initialize(""), Ipopt::Solve_Succeeded);
  Ipopt::SmartPtr<Hs071> nlp = new Hs071;
  const long before = mpc::ldlt_factorisations();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  return {in_effect, status, nlp->x_opt, nlp->f_opt, mpc::ldlt_factorisations() - before};
}

TEST(IpoptLdlt, TheStartUpCheckFindsIpoptsFactorisationsReachingAdvroadsSolver) {
  EXPECT_TRUE(mpc::ldlt_binding_in_effect());
  EXPECT_GT(mpc::detail::probe_factorisations("pardiso"), 0);
}

// The check's criterion: a probe Ipopt solves without us counts nothing (here MUMPS;
// Ipopt's own Pardiso path, unbound, is test_ipopt_unbound.cpp's).
TEST(IpoptLdlt, TheProbeCountsNoFactorisationWhenIpoptSolvesWithoutUs) {
  EXPECT_EQ(mpc::detail::probe_factorisations("mumps"), 0);
}

TEST(IpoptLdlt, LdltAndMumpsBothSolveANonconvexProblemToItsOptimum) {
  const Outcome ldlt = solve_hs071(LinearSolver::ldlt);  // no Pardiso library exists on this machine
  const Outcome mumps = solve_hs071(LinearSolver::mumps);
  EXPECT_EQ(ldlt.in_effect, LinearSolver::ldlt);
  EXPECT_EQ(mumps.in_effect, LinearSolver::mumps);
  ASSERT_EQ(ldlt.status, Ipopt::Solve_Succeeded);
  ASSERT_EQ(mumps.status, Ipopt::Solve_Succeeded);
  EXPECT_GT(ldlt.ldlt_factorisations, 0);
  EXPECT_EQ(mumps.ldlt_factorisations, 0);
  EXPECT_NEAR(ldlt.f, 17.0140173, 1e-6);  // the published optimum
  EXPECT_NEAR(mumps.f, 17.0140173, 1e-6);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ldlt.x[i], mumps.x[i], 1e-7) << "x" << i;
}

}  // namespace
}  // namespace advroad
