#pragma once
// dd-envelope's stop line at the inner nodes: v_{k+1}^2 - 2 b (stop_by - s_{k+1}) <= e_0,
// k + 1 = 1..N, with b = f a_plan the envelope's braking on a straight and stop_by where
// the car must have stopped (SolveData::stop_line_s, _brake; BrakingEnvelope::stop_by)
// when that is a stop: an obstacle or the end of a road known to its end, not the end
// of the stretch loaded so far, which recedes with the car. Every node of a plan, not
// only x_{N+1}, lies within braking at b of the stop.
//
// Why: with x_{N+1} alone bound by V, the optimum at a long horizon cruises and then
// brakes for a stop with U(v)'s full planning a_max over the whole horizon, above the
// envelope (which brakes at f a_plan), with nothing of U(v) left for the plant's
// mismatch: solves fail, and the fallback, braking at the envelope's rate, cannot
// bring the car back under the envelope (country road at 9 s, the route's end:
// docs/design/guarantee.md).
//
// A tightening of SPEC 8.1 that keeps its recursive feasibility: the backward pass never
// brakes harder than b and the smooth envelope lies below the grid values to the right
// of s, so V_s^2(s) <= 2 b (stop_by - s): the old terminal node meets the row, the
// shifted nodes met it before, and a stop never moves back (obstacles only move
// forward, a road's end stays). The step at which a stop first appears (the route's end
// loaded, a new obstacle) is not covered: the old plan knew no line. e_0 = max(0,
// v_0^2 - 2 b (stop_by - s_0)) is a constant of the step: a measured state above the
// line (the plant's mismatch) leaves the NLP feasible by braking at b. Off at the
// terminal node (the envelope row bounds it more tightly) and in the rest set (a plan
// that ends at rest is its own backup).
//
// Its rows are the row group "envelope-stop", in the NLP only where the node could
// reach the line (PathFollowingNlp::screen_envelope_stop_rows); elsewhere they are
// implied by the node's speed bound and the reach of the horizon.
#include <memory>

#include "mpc/ocp_piece.hpp"

namespace advroad::mpc {

inline constexpr const char* kEnvelopeStopGroup = "envelope-stop";

std::unique_ptr<OcpPiece> make_envelope_stop_piece();

// The row's bound e_0 for the step's data (kInfBound when the rows are off).
double envelope_stop_excess(const SolveData& data);

}  // namespace advroad::mpc
