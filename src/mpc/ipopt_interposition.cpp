// The definitions advroad puts in place of libipopt's (see ipopt_interposition.hpp).
//
// Mechanism. libipopt.so calls pardisoinit_, pardiso_, LSL_loadPardisoLib,
// Ipopt::CpuTime and Ipopt::SysTime through its PLT, although it defines all five
// itself. The dynamic linker binds such a call to the first definition in the global
// lookup scope: the executable, then its libraries in load order. An executable
// linked with this object file defines the five (ld exports them, as libipopt
// defines them too), so libipopt's calls land here.
//
// Limits. It takes only when
// - libipopt is a shared library and calls these functions through its PLT: linked
//   -Bsymbolic or -Bsymbolic-functions, built with these functions hidden or
//   protected, or linked statically, its calls stay inside it;
// - this object file is in the executable (or in a shared library that precedes
//   libipopt in the lookup order). From the static advroad_mpc it is pulled in by
//   apply_linear_solver's callers. A library dlopen'ed with RTLD_LOCAL (a plugin) is
//   not in the global scope: libipopt keeps its own definitions there;
// - Ipopt's Pardiso interface calls pardiso_ by name. Later Ipopt versions call
//   functions they look up in the loaded library instead.
// None of this can be seen from the build, so ldlt_binding_in_effect() solves a small
// NLP and counts our factorisations; if none happened, the controller uses MUMPS.
#include "mpc/ipopt_interposition.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpUtils.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>

#include "mpc/sparse_ldlt.hpp"

// --- the clock ----------------------------------------------------------------------
// CPU time becomes the monotonic wall clock (read through the vDSO, no system call),
// system time 0. Nothing in advroad reads Ipopt's timings (solve times come from
// std::chrono), and Ipopt's max_cpu_time, if set, counts wall time. On the country road
// this removes 1.5 million getrusage calls per run, about a fifth of the solve time.
namespace Ipopt {
Number CpuTime() {
  return std::chrono::duration<Number>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
Number SysTime() { return 0.0; }
}  // namespace Ipopt

// --- the linear solver, as Ipopt's Pardiso interface calls it ---------------------
// Supported: matrix type -2 (real symmetric indefinite), phases 11, 12, 13, 22, 23,
// 33 and -1; the solution overwrites the right-hand side (IPARM(6) = 1, as Ipopt
// asks); IPARM(14) reports perturbed pivots, IPARM(22)/(23) the inertia. Each solver
// instance lives in the handle array Ipopt hands in (PT[0]); the only global state is
// the factorisation counter.
namespace {

using advroad::mpc::LdltInertia;
using advroad::mpc::SparseLdlt;

std::atomic<long> factorisation_count{0};

// Pardiso's error codes, as Ipopt's Pardiso interface reads them.
constexpr int kNoError = 0;
constexpr int kInputInconsistent = -1;
constexpr int kNotEnoughMemory = -2;
constexpr int kReorderingProblem = -3;
constexpr int kInternalError = -11;

// Pardiso's IPARM, 0-based as Ipopt indexes it.
constexpr int kIparmRefinementSteps = 6;
constexpr int kIparmPerturbedPivots = 13;
constexpr int kIparmPositive = 21;
constexpr int kIparmNegative = 22;

constexpr int kSymmetricIndefinite = -2;

struct Handle {
  std::unique_ptr<SparseLdlt> ldlt;
  bool analysed = false;
  bool factorised = false;
};

// The calling thread's LdltReuse while an LdltReuseScope lives.
thread_local advroad::mpc::LdltReuse* current_reuse = nullptr;

Handle* new_handle() {
  auto* handle = new Handle;
  if (current_reuse && current_reuse->parked)
    handle->ldlt = std::move(current_reuse->parked);
  else
    handle->ldlt = std::make_unique<SparseLdlt>();
  return handle;
}

void release_handle(Handle* handle) {
  if (handle && handle->ldlt && current_reuse && !current_reuse->parked) current_reuse->parked = std::move(handle->ldlt);
  delete handle;
}

// The solver lives in the first slot of Pardiso's handle array.
int run_phase(void** pt, int phase, int n, const double* a, const int* ia, const int* ja, int nrhs, int* iparm,
              double* b) {
  auto* handle = static_cast<Handle*>(pt[0]);
  if (phase == -1 || phase == 0) {
    release_handle(handle);
    pt[0] = nullptr;
    return kNoError;
  }
  const int first = phase / 10, last = phase % 10;
  if (first < 1 || first > 3 || last < first || last > 3) return kInputInconsistent;
  if (!handle) {
    handle = new_handle();
    pt[0] = handle;
  }
  SparseLdlt& ldlt = *handle->ldlt;
  if (first == 1) {
    handle->analysed = handle->factorised = false;  // stays so if the analysis throws
    ldlt.analyze(n, ia, ja, 1, a);
    handle->analysed = true;
  }
  if (!handle->analysed || ldlt.size() != n) return kInputInconsistent;
  if (first <= 2 && last >= 2) {
    const LdltInertia inertia = ldlt.factorize(a);
    iparm[kIparmPerturbedPivots] = inertia.perturbed;
    iparm[kIparmPositive] = inertia.positive;
    iparm[kIparmNegative] = inertia.negative;
    handle->factorised = true;
    factorisation_count.fetch_add(1, std::memory_order_relaxed);
  }
  if (last == 3) {
    if (!handle->factorised) return kInputInconsistent;
    for (int r = 0; r < nrhs; ++r) ldlt.solve(b + static_cast<long>(r) * n);
    iparm[kIparmRefinementSteps] = 0;
  }
  return kNoError;
}

}  // namespace

namespace advroad::mpc {

LdltReuse::LdltReuse() = default;
LdltReuse::~LdltReuse() = default;

LdltReuseScope::LdltReuseScope(LdltReuse& reuse) : previous_(current_reuse) { current_reuse = &reuse; }
LdltReuseScope::~LdltReuseScope() { current_reuse = previous_; }

}  // namespace advroad::mpc

extern "C" {

// Pardiso 4's initialisation: an empty handle and default parameters.
void pardisoinit_(void* pt, const int* mtype, const int* /*solver*/, int* iparm, double* dparm, int* error) {
  void** handle = static_cast<void**>(pt);
  for (int i = 0; i < 64; ++i) {
    handle[i] = nullptr;
    iparm[i] = 0;
    dparm[i] = 0.0;
  }
  *error = *mtype == kSymmetricIndefinite ? kNoError : kInputInconsistent;
}

void pardiso_(void** pt, const int* /*maxfct*/, const int* /*mnum*/, const int* mtype, const int* phase,
              const int* n, const double* a, const int* ia, const int* ja, const int* /*perm*/, const int* nrhs,
              int* iparm, const int* /*msglvl*/, double* b, double* /*x*/, int* error, double* /*dparm*/) {
  if (*mtype != kSymmetricIndefinite && *phase > 0) {
    *error = kInputInconsistent;
    return;
  }
  // No exception may cross into Ipopt's C calling code.
  try {
    *error = run_phase(pt, *phase, *n, a, ia, ja, *nrhs, iparm, b);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "advroad: %s\n", e.what());
    *error = kReorderingProblem;
  } catch (const std::bad_alloc&) {
    *error = kNotEnoughMemory;
  } catch (...) {
    *error = kInternalError;
  }
}

// Ipopt asks its loader for a Pardiso library before it uses the interface; the entry
// points above are that library.
int LSL_loadPardisoLib(const char* /*libname*/, char* /*msgbuf*/, int /*msglen*/) { return 0; }

}  // extern "C"


// --- the functional check -------------------------------------------------------------
namespace {

// min (x0 - 1)^2 + (x1 - 2)^2 s.t. x0 + x1 = 1: one KKT system [2 I, J^T; J, 0] to
// factorise (indefinite, as every system Ipopt hands over), optimum (0, 1).
class ProbeNlp final : public Ipopt::TNLP {
 public:
  double x_opt[2] = {NAN, NAN};

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = 2;
    m = 1;
    nnz_jac = 2;
    nnz_h = 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    x_l[0] = x_l[1] = -1e20;
    x_u[0] = x_u[1] = 1e20;
    g_l[0] = g_u[0] = 1.0;
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    x[0] = x[1] = 0.0;
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = (x[0] - 1.0) * (x[0] - 1.0) + (x[1] - 2.0) * (x[1] - 2.0);
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    g[0] = 2.0 * (x[0] - 1.0);
    g[1] = 2.0 * (x[1] - 2.0);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    g[0] = x[0] + x[1];
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* v) override {
    if (v == nullptr) {
      row[0] = row[1] = 0;
      col[0] = 0;
      col[1] = 1;
    } else {
      v[0] = v[1] = 1.0;
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index, const Ipopt::Number*,
              bool, Ipopt::Index, Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* v) override {
    if (v == nullptr) {
      row[0] = col[0] = 0;
      row[1] = col[1] = 1;
    } else {
      v[0] = v[1] = 2.0 * obj_factor;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_opt[0] = x[0];
    x_opt[1] = x[1];
  }
};

}  // namespace

namespace advroad::mpc {

long ldlt_factorisations() { return factorisation_count.load(std::memory_order_relaxed); }

namespace detail {

long probe_factorisations(const std::string& ipopt_linear_solver) {
  // Another thread's factorisations may add to the count, but they reach the counter
  // only if the binding is in effect: the answer stays right.
  const long before = ldlt_factorisations();
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetStringValue("linear_solver", ipopt_linear_solver);
    if (app->Initialize("") != Ipopt::Solve_Succeeded) return -1;  // "": no ipopt.opt
    Ipopt::SmartPtr<ProbeNlp> nlp = new ProbeNlp;
    if (app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp))) != Ipopt::Solve_Succeeded) return -1;
    if (!(std::abs(nlp->x_opt[0]) < 1e-6 && std::abs(nlp->x_opt[1] - 1.0) < 1e-6)) return -1;
  } catch (...) {  // e.g. Ipopt's own Pardiso loader, finding no library
    return -1;
  }
  return ldlt_factorisations() - before;
}

}  // namespace detail

bool ldlt_binding_in_effect() {
  static const bool in_effect = detail::probe_factorisations("pardiso") > 0;
  return in_effect;
}

LinearSolver apply_linear_solver(Ipopt::IpoptApplication& app, LinearSolver choice) {
  LinearSolver used = choice;
  if (choice == LinearSolver::ldlt && !ldlt_binding_in_effect()) {
    used = LinearSolver::mumps;
    static std::once_flag warned;
    std::call_once(warned, [] {
      std::fprintf(stderr,
                   "advroad: warning: mpc.linear_solver ldlt is not in effect (Ipopt's Pardiso calls do not reach "
                   "advroad's LDL^T, see src/mpc/ipopt_interposition.cpp); using mumps\n");
    });
  }
  if (!app.Options()->SetStringValue("linear_solver", used == LinearSolver::ldlt ? "pardiso" : "mumps"))
    throw std::logic_error("Ipopt rejected its own linear_solver option");
  return used;
}

}  // namespace advroad::mpc
