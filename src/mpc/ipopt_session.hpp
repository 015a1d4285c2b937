#pragma once
// One Ipopt application solving one TNLP again and again (the MPC's solves): options
// from the configuration, OptimizeTNLP the first time and ReOptimizeTNLP after, the
// per-solve options (iteration cap, warm start, same structure), exceptions turned into
// a failed status, the iteration count and the status names. Its Ipopt calls may come
// from any thread, one at a time: its tags come from its own counter (ipopt_tags.hpp).
#include <coin/IpIpoptApplication.hpp>

#include "mpc/ipopt_interposition.hpp"
#include "mpc/ipopt_tags.hpp"
#include "mpc/mpc_config.hpp"

#include <string>
#include <utility>
#include <vector>

namespace advroad::mpc {

// "Solve_Succeeded", ... (the enumerator's name).
std::string status_name(Ipopt::ApplicationReturnStatus status);
// Solve_Succeeded or Solved_To_Acceptable_Level.
bool converged(Ipopt::ApplicationReturnStatus status);

class IpoptSession {
 public:
  // Options as (name, value) text, typed by Ipopt's registry; InputError naming a
  // rejected option.
  // linear_solver: ldlt falls back to mumps, with a warning, where the binding is not in effect.
  // cold_mu_init: mu_init of solves from a rollout (solve's `cold`).
  IpoptSession(std::vector<std::pair<std::string, std::string>> options, LinearSolver linear_solver,
               double cold_mu_init = 1e-3);

  // One solve of `nlp` with at most max_iter iterations (the configured max_iter when
  // < 0); warm_duals: start from the TNLP's multipliers; same_structure: the variables
  // fixed and the rows are those of the previous solve; cold: the start is a rollout,
  // not a previous optimum, and the barrier starts at cold_mu_init instead of the
  // configured mu_init. Never throws: an exception from Ipopt is
  // Unrecoverable_Exception, and the application starts afresh.
  Ipopt::ApplicationReturnStatus solve(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, int max_iter, bool warm_duals,
                                       bool same_structure, bool cold = false);
  // Iterations of the last solve.
  int iteration_count() const;
  int configured_max_iter() const { return configured_max_iter_; }

 private:
  void make_application();

  std::vector<std::pair<std::string, std::string>> options_;
  LinearSolver linear_solver_;
  IpoptTagCounter tags_;  // before app_: its objects' tags come from it
  LdltReuse ldlt_reuse_;  // before app_: app_'s solver may be parked in it
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  int configured_max_iter_ = 3000;
  double cold_mu_init_;
  double configured_mu_init_ = 0.1;  // Ipopt's default
  bool optimized_once_ = false;
};

}  // namespace advroad::mpc
