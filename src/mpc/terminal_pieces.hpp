#pragma once
// The pieces at the terminal node x_{N+1} (SPEC sections 3 and 5): the terminal cost,
// Z_DD's two speed rows and the network's row h_nn(x_{N+1}) >= c. Terminal sets
// (terminal_set.hpp) choose which of the constraint pieces their NLP has.
#include <memory>

#include "mpc/ocp_piece.hpp"

namespace advroad::mpc {

// q_d_terminal d^2 + q_mu_terminal mu^2 - q_progress s_{N+1}.
std::unique_ptr<OcpPiece> make_terminal_cost_piece();
// kmax v^2 - a_max (1 -+ d kmax) <= 0 with kmax = data.zdd_kmax (0: the trivial rows
// -a_max <= 0).
std::unique_ptr<OcpPiece> make_zdd_speed_rows_piece();
// h_nn(d, mu, v / sqrt(f); data.network_kmax) >= data.nn_cutoff when data.network_on,
// else the inactive row 0 in [-1, 1]; f = accel_limit / a_comb_max.
std::unique_ptr<OcpPiece> make_network_row_piece();

}  // namespace advroad::mpc
