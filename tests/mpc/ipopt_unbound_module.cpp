// advroad's Ipopt interposition built into a module that test_ipopt_unbound.cpp loads
// with dlopen(RTLD_LOCAL): its definitions of pardiso_ and the rest are then outside
// the global lookup scope, so libipopt (loaded before, by the test executable) keeps
// calling its own. The entry points report what the functional check makes of that.
#include <coin/IpIpoptApplication.hpp>

#include <string>

#include "mpc/ipopt_interposition.hpp"

extern "C" {

int advroad_test_binding_in_effect() { return advroad::mpc::ldlt_binding_in_effect() ? 1 : 0; }

long advroad_test_probe(const char* ipopt_linear_solver) {
  return advroad::mpc::detail::probe_factorisations(ipopt_linear_solver);
}

// Applies mpc.linear_solver ldlt to a new IpoptApplication; returns 1 if the solver
// in effect is mumps and the application's option says so, 0 otherwise.
int advroad_test_apply_ldlt_gives_mumps() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const auto used = advroad::mpc::apply_linear_solver(*app, advroad::LinearSolver::ldlt);
  std::string option;
  app->Options()->GetStringValue("linear_solver", option, "");
  return used == advroad::LinearSolver::mumps && option == "mumps" ? 1 : 0;
}

}  // extern "C"
