// The paper grid, full size, one kmax: the fast algorithm gives the naive bytes.
#include <gtest/gtest.h>

#include "safeset/kernel_solver.hpp"
#include "safeset/naive_kernel.hpp"

using namespace advroad;

TEST(KernelFullGrid, FastEqualsNaiveAtKmax01) {
  const KernelSpec spec = paper_spec(VehicleParams{}, LaneWidths{}, 0.1);
  const Kernel fast = compute_kernel(spec);
  EXPECT_EQ(fast.safe, reference::naive_kernel(spec));
  std::printf("kmax 0.1: %lld safe of %lld cells in K^0, %d passes\n", static_cast<long long>(fast.stats.safe_cells),
              static_cast<long long>(fast.stats.constraint_cells), fast.stats.passes);
}
