// Times the fast kernel algorithm against the naive sweep on the paper grid, in the
// same run, and checks they give the same bytes. Prints a table; not a test.
//   bench_kernel [kmax ...]      (default: 0.1 0.01 0.001)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "safeset/kernel_solver.hpp"
#include "safeset/naive_kernel.hpp"

int main(int argc, char** argv) {
  using namespace advroad;
  std::vector<double> kmaxes;
  for (int i = 1; i < argc; ++i) kmaxes.push_back(std::atof(argv[i]));
  if (kmaxes.empty()) kmaxes = {0.1, 0.01, 0.001};
  std::printf("%-8s %10s %8s %10s %8s %10s %9s %s\n", "kmax", "naive_s", "sweeps", "fast_s", "passes", "evals", "speedup",
              "identical");
  bool all_same = true;
  for (double kmax : kmaxes) {
    const KernelSpec spec = paper_spec(VehicleParams{}, LaneWidths{}, kmax);
    const Kernel fast = compute_kernel(spec);
    int sweeps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<std::uint8_t> naive = reference::naive_kernel(spec, &sweeps);
    const double naive_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool same = naive == fast.safe;
    all_same = all_same && same;
    std::printf("%-8g %10.3f %8d %10.3f %8d %10lld %8.1fx %s\n", kmax, naive_s, sweeps, fast.stats.seconds, fast.stats.passes,
                static_cast<long long>(fast.stats.successor_evaluations), naive_s / fast.stats.seconds, same ? "yes" : "NO");
    std::fflush(stdout);
  }
  return all_same ? 0 : 1;
}
