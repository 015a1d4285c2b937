#include "mpc/solve_attempts.hpp"

#include <algorithm>

namespace advroad::mpc {

std::vector<SolveAttempt> solve_attempts(const AttemptInputs& in) {
  std::vector<SolveAttempt> attempts;
  const bool margin_try = in.after_full && in.try_margin;
  SolveAttempt first;
  first.terminal = in.terminal;
  first.full_accel = first.reported_full_accel = !in.try_margin;
  first.warm_duals = in.plan_duals && !margin_try;
  first.may_reuse_structure = true;
  first.max_iter = in.injected  ? in.injected_max_iter
                   : margin_try ? std::min(kMarginTryIterations, in.configured_max_iter)
                                : -1;
  attempts.push_back(first);
  if (in.injected) return attempts;
  if (in.cold_start) {
    // From a rollout neither barrier start converges everywhere (docs/design/tried.md:
    // on a development version of the cold start, each alone refused some of the
    // falsifier's 9 s starts that the other took, and 1e-3 alone never started a car at
    // rest at 14 s on a short road). Both, in turn.
    SolveAttempt cold = first;
    cold.kind = SolveAttempt::Kind::cold_barrier_retry;
    cold.cold_barrier = true;
    attempts.push_back(cold);
  }

  TerminalChoice last_tried = in.terminal;
  if (in.terminal_retry) {
    SolveAttempt retry;
    retry.kind = SolveAttempt::Kind::terminal_retry;
    retry.terminal = last_tried = *in.terminal_retry;
    retry.reported_full_accel = first.reported_full_accel;
    attempts.push_back(retry);
  }
  if (in.try_margin) {
    // The plan rode the margin's boundary and the plant's state left it: once more
    // from the same warm start (primal only) with the full a_max, still inside U(v).
    SolveAttempt full;
    full.kind = SolveAttempt::Kind::full_accel_retry;
    full.terminal = last_tried;
    full.full_accel = full.reported_full_accel = true;
    full.primal_only = true;
    attempts.push_back(full);
  }
  return attempts;
}

}  // namespace advroad::mpc
