#pragma once
// The traffic's stage constraint (SPEC 8.2): s_{k+1} <= PathLimit::at(t_{k+1}) at every
// node k + 1 = 1..N+1, whatever the terminal set. Its rows are the optional row group
// "path-limit": in the NLP only where the limit is within reach of the horizon
// (PathFollowingNlp::screen_path_limit_rows), so without traffic the problem is the
// one without the piece.
#include <memory>

#include "mpc/ocp_piece.hpp"

namespace advroad::mpc {

inline constexpr const char* kPathLimitGroup = "path-limit";

std::unique_ptr<OcpPiece> make_path_limit_piece();

// The largest s the reference point can reach t seconds from now, from s0 at v0 with
// at most accel_limit of acceleration (with room for the path's stretch off the
// centreline, ds/dt = v cos(mu) / (1 - d kappa), up to a factor 2).
double reachable_s(double s0, double v0, double accel_limit, double t);

}  // namespace advroad::mpc
