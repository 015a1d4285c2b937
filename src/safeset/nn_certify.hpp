#pragma once
// The network's set {h_nn >= c} against a grid kernel (advroad nn-certify): the
// aggregate errors over the kernel's cells, and the errors on the network's boundary
// h_nn = c, where the MPC's optimiser pushes its terminal state (the cost rewards
// progress, so the terminal constraint is active at the solution).
//
// Boundary sampling. A lattice refines the kernel's grid `refine` times per axis
// (same box: d over the trained lane, mu over +-mu_max, v from 0 to the grid's top
// speed). Along every lattice edge (in d, mu and v) where h_nn - c changes sign, a
// bisection (`bisection_steps` halvings of the edge, batched over all edges) finds
// the level set; the sample is the end of the final bracket on the safe side
// (h_nn >= c: a state the network accepts). A sample is a boundary false positive
// when the grid kernel does not hold it: its nearest cell (the kernel's own
// projection rule, SPEC section 4) is unsafe. The grid knows nothing between a safe
// and an unsafe grid point, so a network whose boundary lies anywhere in that band is
// consistent with the kernel, and about half of its boundary samples round to the
// unsafe side; a false positive is *beyond the grid* when none of the 8 grid points
// around it (its grid box) is safe. For each false positive: the distance to the
// kernel in cells (the smallest L-inf index distance from its nearest cell to a safe
// cell, searched up to kMaxCellDistance) and the speed excess (v minus the highest
// safe speed of its (d, mu) column at or below it).
//
// The planning margin. The controller plans with a_max' = f a_max and evaluates the
// network at v / sqrt(f) (mpc/terminal_pieces.cpp); a kernel computed for a_max'
// is compared with h_nn(d, mu, v / sqrt(f), kmax). f = 1: the network as is.
#include <array>
#include <cstdint>

#include "safeset/kernel_solver.hpp"
#include "safeset/nn_kernel.hpp"

namespace advroad {

struct NnSampling {
  int refine = 1;            // lattice steps per kernel grid step and axis (1: the grid itself)
  int bisection_steps = 12;  // halvings of a lattice edge
};

// Search radius [cells] of the distance from a false positive to the kernel; further
// ones count as kMaxCellDistance + 1.
constexpr int kMaxCellDistance = 4;

struct BoundaryFalsePositive {
  double d = 0.0, mu = 0.0, v = 0.0;
  int cells_to_safe = 0;     // 1 .. kMaxCellDistance + 1
  double v_excess = -1.0;    // [m/s]; < 0: no safe cell at or below it in its column
};

struct NnCertification {
  double kmax = 0.0;
  double accel_fraction = 1.0;  // f: the kernel's a_max over the network's
  std::int64_t cells = 0, safe_cells = 0;
  std::int64_t false_positive = 0;  // cells the network accepts and the kernel does not
  std::int64_t false_negative = 0;  // cells the kernel holds and the network refuses
  std::array<int, 3> lattice{};     // boundary lattice points per axis
  std::int64_t boundary_samples = 0;
  std::int64_t boundary_false_positive = 0;  // nearest cell unsafe
  std::int64_t boundary_beyond_grid = 0;     // ... and no safe grid point around it
  // Boundary false positives by distance to the kernel: [i] = i + 1 cells, the last
  // kMaxCellDistance + 1 and more.
  std::array<std::int64_t, kMaxCellDistance + 1> boundary_fp_by_cells{};
  bool has_worst = false;
  BoundaryFalsePositive worst;  // the farthest from the kernel (cells, then speed excess)
  double seconds = 0.0;
};

// Compares the network with `kernel` (its kmax, its grid). InputError when the
// sampling is out of range (refine < 1 or > 8, bisection_steps < 1 or > 60) or
// accel_fraction not in (0, 1].
NnCertification certify_network(const NnKernel& network, const Kernel& kernel, double accel_fraction,
                                const NnSampling& sampling = {});

}  // namespace advroad
