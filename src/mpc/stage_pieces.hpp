#pragma once
// The stage pieces of the path-following OCP (SPEC section 3), in row order:
// trapezoid dynamics (4 rows), tracking cost, combined acceleration U(v) with the
// lateral comfort cost (1 row), longitudinal comfort cost, input-rate cost, and the
// road rows of x_{k+1} (4 rows, the optional row group "road"), the traffic's path
// limit on s_{k+1} (1 row, the optional row group "path-limit", path_limit_piece.hpp).
#include <memory>
#include <vector>

#include "mpc/ocp_piece.hpp"

namespace advroad::mpc {

// Name of the road rows' group (screened per node, see PathFollowingNlp).
inline constexpr const char* kRoadGroup = "road";

std::vector<std::unique_ptr<OcpPiece>> path_following_stage_pieces();

}  // namespace advroad::mpc
