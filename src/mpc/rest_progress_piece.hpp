#pragma once
// dd-envelope's penalty on the progress of every node while the rest set is the
// terminal set (terminal_envelope.cpp's envelope-rest: v_{N+1} = 0, s_{N+1} <= stop_by):
// w sum_{k=1..N+1} s_k, w = SolveData::rest_progress_penalty (0: off), small against
// the terminal reward q_progress s_{N+1}, which still takes the plan to the stop.
//
// Why: with the terminal reward alone, the rest set's optimum brakes gently to rest
// exactly at the bound on s_{N+1}, with many resting nodes whose v_k >= 0 is only
// weakly active (multipliers 0.01 to 0.3, nearly degenerate complementarity), and
// Ipopt stalls there for 60 to 200 iterations (docs/design/guarantee.md). With the
// penalty every node that moves costs w per metre it is ahead: v_k >= 0 at the resting
// nodes has a clear multiplier. (A reward on each node's progress instead, meant to
// take the plan to the stop early, made it worse: docs/design/tried.md.) A cost term
// only: the feasible set, and with it the candidate and the recursive feasibility of
// SPEC 8.1, is unchanged.
#include <memory>

#include "mpc/ocp_piece.hpp"

namespace advroad::mpc {

std::unique_ptr<OcpPiece> make_rest_progress_piece();

}  // namespace advroad::mpc
