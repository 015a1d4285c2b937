#pragma once
// What advroad puts in place of parts of libipopt (Ipopt 3.11, as Debian builds it),
// and how the controller finds out whether that took.
//
// Two replacements, both defined in ipopt_interposition.cpp:
// - the linear solver: Ipopt's Pardiso interface calls the C entry points
//   LSL_loadPardisoLib, pardisoinit_ and pardiso_; ours factorise with advroad's sparse
//   LDL^T (mpc/sparse_ldlt.hpp), so `linear_solver ldlt` is Ipopt's `linear_solver
//   pardiso` with no Pardiso library anywhere. (Ipopt 3.11 offers no other way to plug
//   in a solver: MUMPS is built in, HSL and Pardiso are loaded by name at run time.)
// - the clock: Ipopt::CpuTime and Ipopt::SysTime (each a getrusage system call, about
//   110 per Ipopt iteration, with no option to turn them off before Ipopt 3.13) become
//   the monotonic clock and 0.
//
// The mechanism is the dynamic linker's symbol interposition, and it has limits. See
// the .cpp; in short: libipopt must be a shared library that calls these functions
// through its PLT (not linked -Bsymbolic), and the definitions must come before
// libipopt's in the global lookup scope (they do in an executable linked with
// advroad_mpc; they do not in a library dlopen'ed with RTLD_LOCAL). Hence the
// functional check below instead of trusting the build.
#include <memory>
#include <string>

#include "mpc/mpc_config.hpp"

namespace Ipopt {
class IpoptApplication;
}

namespace advroad::mpc {

// Factorisations advroad's LDL^T has done for Ipopt in this process (any thread).
long ldlt_factorisations();

// Whether Ipopt's factorisations reach advroad's LDL^T in this process: solves a
// two-variable NLP through an IpoptApplication with linear_solver pardiso (once per
// process, a few milliseconds) and checks that our factorisation was called and the
// optimum found.
bool ldlt_binding_in_effect();

// Sets app's Ipopt option linear_solver for `choice` (ldlt: pardiso, i.e. ours) and
// returns the solver in effect. When ldlt is asked for but the binding is not in
// effect: mumps, with a warning on stderr (once per process).
LinearSolver apply_linear_solver(Ipopt::IpoptApplication& app, LinearSolver choice);

class SparseLdlt;

// Where an application's LDL^T waits between its solves. Ipopt 3.11 frees its linear
// solver (Pardiso's phase -1) whenever it initialises the algorithm again, at the start
// of every ReOptimizeTNLP; a solver freed while an LdltReuseScope lives is parked in
// its LdltReuse and handed to the next one the application asks for. Its analysis is
// kept for a matrix with the same pattern and delayed nodes (SparseLdlt::analyze):
// the analysis is a function of that input, so reuse changes no result, only the time.
struct LdltReuse {
  LdltReuse();
  ~LdltReuse();
  LdltReuse(const LdltReuse&) = delete;
  LdltReuse& operator=(const LdltReuse&) = delete;
  std::unique_ptr<SparseLdlt> parked;
};

// Makes `reuse` the calling thread's while the scope lives (as IpoptTagScope does for
// the tags: an application may be solved on any thread, one at a time).
class LdltReuseScope {
 public:
  explicit LdltReuseScope(LdltReuse& reuse);
  ~LdltReuseScope();
  LdltReuseScope(const LdltReuseScope&) = delete;
  LdltReuseScope& operator=(const LdltReuseScope&) = delete;

 private:
  LdltReuse* previous_;
};

namespace detail {
// The check's probe: our factorisations counted while the probe NLP is solved with
// Ipopt's linear_solver `ipopt_linear_solver`; -1 when Ipopt fails or misses the optimum.
long probe_factorisations(const std::string& ipopt_linear_solver);
}  // namespace detail

}  // namespace advroad::mpc
