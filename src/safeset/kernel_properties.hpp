#pragma once
// Checks any computed kernel can be held to: inside K^0, a fixed point of the
// kernel operator, and containing (nearly all of) the grid's Z_DD cells.
#include <cstdint>

#include "safeset/kernel_solver.hpp"

namespace advroad {

struct KernelCheck {
  bool subset_of_constraint_set = true;
  std::int64_t cells_without_successor = 0;  // safe cells that break the fixed point
  std::int64_t dd_cells = 0;                 // grid cells with mu = 0 inside Z_DD
  std::int64_t dd_cells_inside = 0;          // ... of which in the kernel
};

// Re-derives every safe cell's successors with the plain formula (the game decides
// whether one input must serve every curvature).
KernelCheck check_kernel(const Kernel& kernel);

}  // namespace advroad
