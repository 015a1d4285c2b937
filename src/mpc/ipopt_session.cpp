#include "mpc/ipopt_session.hpp"

#include <coin/IpSolveStatistics.hpp>

#include "model/error.hpp"
#include "mpc/ipopt_interposition.hpp"

namespace advroad::mpc {
namespace {

void apply_option(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app.RegOptions()->GetOption(name);
  bool ok = Ipopt::IsValid(option);
  if (ok) {
    switch (option->Type()) {
      case Ipopt::OT_Number: ok = app.Options()->SetNumericValue(name, std::stod(value)); break;
      case Ipopt::OT_Integer: ok = app.Options()->SetIntegerValue(name, std::stoi(value)); break;
      default: ok = app.Options()->SetStringValue(name, value); break;
    }
  }
  if (!ok) throw InputError("Ipopt option '" + name + "' = '" + value + "' was rejected");
}

}  // namespace

std::string status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

bool converged(Ipopt::ApplicationReturnStatus status) {
  return status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
}

IpoptSession::IpoptSession(std::vector<std::pair<std::string, std::string>> options, LinearSolver linear_solver,
                           double cold_mu_init)
    : options_(std::move(options)), linear_solver_(linear_solver), cold_mu_init_(cold_mu_init) {
  make_application();
}

void IpoptSession::make_application() {
  const IpoptTagScope tags(tags_);
  app_ = IpoptApplicationFactory();
  for (const auto& [name, value] : options_) {
    apply_option(*app_, name, value);
    if (name == "max_iter") configured_max_iter_ = std::stoi(value);
    if (name == "mu_init") configured_mu_init_ = std::stod(value);
  }
  apply_linear_solver(*app_, linear_solver_);  // mumps, with a warning, if ldlt is not bound
  if (app_->Initialize() != Ipopt::Solve_Succeeded) throw InputError("Ipopt could not be initialised");
  optimized_once_ = false;
}

Ipopt::ApplicationReturnStatus IpoptSession::solve(const Ipopt::SmartPtr<Ipopt::TNLP>& nlp, int max_iter,
                                                   bool warm_duals, bool same_structure, bool cold) {
  Ipopt::OptionsList& options = *app_->Options();
  // The configured mu_init (1e-6) suits a warm start near the last optimum; from a
  // rollout the controller also tries mpc.cold_start_mu_init (solve_attempts.cpp).
  options.SetNumericValue("mu_init", cold ? cold_mu_init_ : configured_mu_init_);
  options.SetIntegerValue("max_iter", max_iter >= 0 ? max_iter : configured_max_iter_);
  options.SetStringValue("warm_start_init_point", warm_duals ? "yes" : "no");
  // Ipopt reports most failures by status, but some (e.g. INVALID_WARMSTART) escape
  // as exceptions: every one of them is a failed solve, never a crash.
  try {
    const IpoptTagScope tags(tags_);
    const LdltReuseScope reuse(ldlt_reuse_);
    if (!optimized_once_) {
      optimized_once_ = true;
      return app_->OptimizeTNLP(nlp);
    }
    // Same fixed variables and sizes: Ipopt reuses its structure. It still frees its
    // linear solver and asks for a new analysis on every re-initialisation; the LDL^T
    // parked in ldlt_reuse_ answers that from its kept analyses.
    options.SetStringValue("warm_start_same_structure", same_structure ? "yes" : "no");
    return app_->ReOptimizeTNLP(nlp);
  } catch (...) {
    make_application();  // its state is unknown: start afresh next time
    return Ipopt::Unrecoverable_Exception;
  }
}

int IpoptSession::iteration_count() const {
  return Ipopt::IsValid(app_->Statistics()) ? app_->Statistics()->IterationCount() : 0;
}

}  // namespace advroad::mpc
