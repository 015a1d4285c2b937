#pragma once
// The falsifier's optimiser: one restart of a derivative-free global search on the
// unit cube (NLopt's CRS2 with local mutation, Kaelo & Ali 2006), then a local
// polish from its best point (NLopt's Sbplx, Rowan's subplex variant of
// Nelder-Mead) with what is left of the budget. CRS2 is sequential; advroad
// falsify runs independent restarts as parallel processes (--jobs).
#include <cstdint>
#include <functional>
#include <vector>

namespace advroad {

struct SearchSettings {
  int dimension = 1;
  int budget = 100;              // objective evaluations, at most
  std::uint64_t seed = 1;        // NLopt's random numbers (CRS2's population)
  double local_fraction = 0.25;  // of the budget for the local polish
  bool random_start = false;     // CRS2 from a random point (else the cube's centre)
};

// Minimises `objective` over [0, 1]^dimension with exactly `budget` evaluations
// (when a phase stops early, the local search restarts from a random point).
// Returns the best point found.
std::vector<double> minimise_on_unit_cube(const SearchSettings& settings,
                                          const std::function<double(const std::vector<double>&)>& objective);

}  // namespace advroad
