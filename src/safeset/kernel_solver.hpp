#pragma once
// Fast discriminating-kernel algorithm. Same greatest fixed point as the naive
// sweep of K^{n+1} = {z in K^n : for all kappa exists u : g(z,u,kappa) in K^n},
// bit for bit, found with far fewer successor evaluations:
//  - every (cell, kappa) keeps a witness: the input whose projected successor was
//    last found safe. A cell is looked at again only when its witness cell is lost,
//    and the search resumes after the witness (inputs tried before had unsafe
//    successors, and the safe set only shrinks, so they stay unsafe);
//  - inputs are tried in the order most likely to hold the car steady (steering
//    near atan(kappa L), small |a|); the order does not change the result;
//  - admissible inputs, their order, tan(delta) and the successor's speed index are
//    computed once per (v, kappa); RK4 stage values that do not depend on the
//    acceleration are shared across it;
//  - cells are processed in parallel (OpenMP); removing a cell early is always
//    sound, so threads may see each other's removals at any time.
// The successor is computed with the same IEEE operations as rk4_step() in
// model/curvilinear.hpp, through the same helper functions, in the floating-point
// forms of SPEC section 4 that reproduce the published reference kernels byte for
// byte; build without -ffast-math and FMA contraction.
#include <cstdint>
#include <functional>
#include <vector>

#include "safeset/kernel_grid.hpp"

namespace advroad {

struct KernelStats {
  int passes = 0;                       // passes over the live cells (first one included)
  std::int64_t successor_evaluations = 0;
  std::int64_t safe_cells = 0;
  std::int64_t constraint_cells = 0;    // |K^0|
  double seconds = 0.0;
};

struct Kernel {
  KernelSpec spec;
  std::vector<std::uint8_t> safe;  // one byte (0/1) per cell, d fastest, then mu, then v
  KernelStats stats;
};

// Called after each pass with the pass number and the cells still safe.
using KernelProgress = std::function<void(int pass, std::int64_t safe_cells)>;

// Validates the spec (InputError on bad values) and computes the kernel.
Kernel compute_kernel(const KernelSpec& spec, const KernelProgress& progress = {});

// K^0 on the grid (the start of every algorithm).
std::vector<std::uint8_t> constraint_set(const KernelSpec& spec);

}  // namespace advroad
