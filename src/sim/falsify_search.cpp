#include "sim/falsify_search.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <limits>
#include <random>

namespace advroad {
namespace {

struct Budgeted {
  const std::function<double(const std::vector<double>&)>* objective = nullptr;
  int used = 0, budget = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
};

// NLopt's callback: counts evaluations and keeps the best (NLopt's own best may be
// lost when a phase ends by an exception).
double counted(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  Budgeted& b = *static_cast<Budgeted*>(data);
  if (b.used >= b.budget) throw nlopt::forced_stop();
  ++b.used;
  const double f = (*b.objective)(x);
  if (f < b.best || b.best_x.empty()) {
    b.best = f;
    b.best_x = x;
  }
  return f;
}

void run_phase(nlopt::opt& opt, std::vector<double> x, Budgeted& b, int evaluations) {
  opt.set_lower_bounds(std::vector<double>(x.size(), 0.0));
  opt.set_upper_bounds(std::vector<double>(x.size(), 1.0));
  opt.set_min_objective(counted, &b);
  opt.set_maxeval(evaluations);
  double f = 0.0;
  try {
    opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
  } catch (const std::runtime_error&) {
    // nlopt::roundoff_limited and the like: keep what was found.
  }
}

double unit_random(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<double> minimise_on_unit_cube(const SearchSettings& settings,
                                          const std::function<double(const std::vector<double>&)>& objective) {
  const auto n = static_cast<unsigned>(settings.dimension);
  nlopt::srand(settings.seed);
  std::mt19937_64 rng(settings.seed);  // seeded, so that a run is reproducible
  Budgeted b;
  b.objective = &objective;
  b.budget = settings.budget;
  const int local = static_cast<int>(settings.local_fraction * settings.budget);
  const int global = settings.budget - local;
  {
    nlopt::opt crs(nlopt::GN_CRS2_LM, n);
    // CRS2's default population, 10 (n + 1), would take a small budget whole;
    // it needs at least n + 1 points.
    crs.set_population(static_cast<unsigned>(std::clamp(global / 2, static_cast<int>(n) + 1, 10 * static_cast<int>(n + 1))));
    // The first restart starts from the centre of the cube, the others from a
    // random point (CRS2 puts its start in the population).
    std::vector<double> x0(n, 0.5);
    if (settings.random_start)
      for (double& xi : x0) xi = unit_random(rng);
    run_phase(crs, x0, b, global);
  }
  // The local polish from the best point; if it converges early, again from a
  // random point of the cube.
  std::vector<double> start = b.best_x.empty() ? std::vector<double>(n, 0.5) : b.best_x;
  while (b.used < b.budget) {
    const int before = b.used;
    nlopt::opt sbplx(nlopt::LN_SBPLX, n);
    sbplx.set_initial_step(std::vector<double>(n, 0.1));
    run_phase(sbplx, start, b, b.budget - b.used);
    if (b.used == before) break;
    for (double& xi : start) xi = unit_random(rng);
  }
  return b.best_x;
}

}  // namespace advroad
