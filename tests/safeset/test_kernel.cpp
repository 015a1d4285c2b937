// The fast kernel algorithm against the naive sweep, and the kernel's properties.
#include <gtest/gtest.h>

#include "model/error.hpp"
#include "safeset/discriminating_domain.hpp"
#include "safeset/kernel_solver.hpp"
#include "safeset/kernel_properties.hpp"
#include "safeset/naive_kernel.hpp"

using namespace advroad;

namespace {

KernelSpec reduced_spec(double kmax, Game game) {
  KernelSpec spec = paper_spec(VehicleParams{}, LaneWidths{}, kmax, 21, 17, 27);
  spec.game = game;
  return spec;
}

}  // namespace

class KernelEquality : public ::testing::TestWithParam<std::tuple<double, Game>> {};

TEST_P(KernelEquality, FastEqualsNaiveBitForBit) {
  const auto [kmax, game] = GetParam();
  const KernelSpec spec = reduced_spec(kmax, game);
  const Kernel fast = compute_kernel(spec);
  const std::vector<std::uint8_t> naive = reference::naive_kernel(spec);
  ASSERT_EQ(fast.safe.size(), naive.size());
  EXPECT_EQ(fast.safe, naive);
  EXPECT_GT(fast.stats.safe_cells, 0);
  EXPECT_LT(fast.stats.safe_cells, fast.stats.constraint_cells);
}

INSTANTIATE_TEST_SUITE_P(ReducedGrids, KernelEquality,
                         ::testing::Combine(::testing::Values(0.1, 0.05, 0.01, 0.004, 0.001),
                                            ::testing::Values(Game::disc, Game::robust)));

TEST(Kernel, FinerInputGridsAndAsymmetricLaneStillMatchNaive) {
  KernelSpec spec = paper_spec(VehicleParams{}, LaneWidths{1.4, 1.2}, 0.02, 25, 19, 23);
  spec.n_delta = 11;
  spec.n_accel = 7;
  spec.n_kappa = 3;
  EXPECT_EQ(compute_kernel(spec).safe, reference::naive_kernel(spec));
}

TEST(Kernel, PropertiesHoldOnComputedKernels) {
  for (double kmax : {0.1, 0.01}) {
    for (Game game : {Game::disc, Game::robust}) {
      const KernelSpec spec = paper_spec(VehicleParams{}, LaneWidths{}, kmax, 41, 33, 55);
      KernelSpec typed = spec;
      typed.game = game;
      const Kernel kernel = compute_kernel(typed);
      const KernelCheck check = check_kernel(kernel);
      EXPECT_TRUE(check.subset_of_constraint_set) << kmax;
      EXPECT_EQ(check.cells_without_successor, 0) << kmax;
      if (game == Game::disc) {
        // Z_DD cells of the grid (mu = 0 row, v under the Z_DD bound) are nearly
        // all in the kernel; the few that are not lose a successor to rounding.
        std::printf("kmax %g: Z_DD grid cells inside the kernel: %lld / %lld (%.2f %%)\n", kmax,
                    static_cast<long long>(check.dd_cells_inside), static_cast<long long>(check.dd_cells),
                    100.0 * check.dd_cells_inside / check.dd_cells);
        EXPECT_GT(check.dd_cells, 0);
        EXPECT_GE(double(check.dd_cells_inside) / check.dd_cells, 0.95);
      }
    }
  }
}

TEST(Kernel, RobustSetIsInsideDiscriminatingKernel) {
  const KernelSpec disc = reduced_spec(0.05, Game::disc);
  const KernelSpec robust = reduced_spec(0.05, Game::robust);
  const auto a = compute_kernel(disc).safe, b = compute_kernel(robust).safe;
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_LE(b[i], a[i]) << "cell " << i;
}

TEST(Kernel, BadSpecsAreRejected) {
  const VehicleParams car;
  EXPECT_THROW(compute_kernel(paper_spec(car, {}, 0.0)), InputError);
  EXPECT_THROW(compute_kernel(paper_spec(car, {}, -0.01)), InputError);
  EXPECT_THROW(compute_kernel(paper_spec(car, {}, 0.5)), InputError);
  EXPECT_THROW(compute_kernel(paper_spec(car, {}, 0.1, 1, 81, 135)), InputError);
  EXPECT_THROW(compute_kernel(paper_spec(car, {0.9, 0.9}, 0.1)), InputError);
  KernelSpec spec = paper_spec(car, {}, 0.1, 11, 11, 11);
  spec.ts = 0.0;
  EXPECT_THROW(compute_kernel(spec), InputError);
}
