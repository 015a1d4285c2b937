#pragma once
// The solve attempts of one MPC step, as an explicit list tried in order until one
// converges (SPEC section 3, fallbacks):
//  1. the terminal set's choice with the planning margin's a_max, warm duals when the
//     plan's form is unchanged; after a full-a_max step a margin *try* (primal only, at
//     most kMarginTryIterations iterations) while the car is slow enough for the margin,
//     else directly the full a_max;
//  2. the terminal set's retry rule (nndk-adaptive: Z_DD), primal start;
//  3. the full a_max with the set last tried, primal only (only after a margin attempt).
// A fault-injected step has attempt 1 only, with the injected iteration limit.
#include <optional>
#include <vector>

#include "mpc/terminal_set.hpp"

namespace advroad::mpc {

// After a solve that needed the full a_max, the next step tries the margin again
// from that solution without its duals (the solution violates the margin's U(v): with
// its duals a margin solve crawls to the iteration limit) and at most
// kMarginTryIterations iterations, then the full a_max. Skipping margin tries for a
// fixed number of steps instead (measured on the mixed-bends road, tests/nndk: 20)
// lets the car into a bend on full-a_max plans and off the road.
inline constexpr int kMarginTryIterations = 15;

struct SolveAttempt {
  enum class Kind { first, cold_barrier_retry, terminal_retry, full_accel_retry };
  Kind kind = Kind::first;
  TerminalChoice terminal;
  bool full_accel = false;  // U(v) and Z_DD at the car's a_max, not the planning margin's
  // MpcStepResult::full_accel when this attempt is the last one made. The terminal
  // retry plans with the margin but keeps the first attempt's report.
  bool reported_full_accel = false;
  bool warm_duals = false;          // Ipopt starts from the warm start's multipliers
  bool primal_only = false;         // the warm start's duals are dropped
  bool may_reuse_structure = false; // Ipopt may keep its structure (same form and rows)
  int max_iter = -1;                // < 0: the configured max_iter
  bool cold_barrier = false;        // Ipopt's barrier starts at mpc.cold_start_mu_init
};

struct AttemptInputs {
  TerminalChoice terminal;                       // the terminal set's choice
  std::optional<TerminalChoice> terminal_retry;  // its retry rule's, if any
  bool try_margin = true;   // plan with the margin (false: the car is too fast for it)
  bool after_full = false;  // the previous step's plan needed the full a_max
  bool plan_duals = false;  // the warm start has duals of a plan with the same form
  bool cold_start = false;  // the warm start is the model rolled out (no plan)
  bool injected = false;    // FaultInjection: this step's solve fails on purpose
  int injected_max_iter = 0;
  int configured_max_iter = 3000;
};

std::vector<SolveAttempt> solve_attempts(const AttemptInputs& in);

}  // namespace advroad::mpc
