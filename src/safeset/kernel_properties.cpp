#include "safeset/kernel_properties.hpp"

#include <cmath>

#include "safeset/discriminating_domain.hpp"

namespace advroad {
namespace {

bool input_keeps_safe(const Kernel& k, const ReducedState<double>& z, double delta, double a, double kappa) {
  const std::int64_t next = k.spec.successor_cell(z, delta, a, kappa);
  return next >= 0 && k.safe[next];
}

bool has_safe_successors(const Kernel& k, const ReducedState<double>& z) {
  const KernelSpec& s = k.spec;
  const Axis steer = s.delta_axis(z.v), accel = s.accel_axis(), kappa = s.kappa_axis();
  auto exists_input = [&](auto&& keeps) {
    for (int m = 0; m < s.n_delta; ++m)
      for (int n = 0; n < s.n_accel; ++n)
        if (s.admissible(z.v, steer.value(m), accel.value(n)) && keeps(steer.value(m), accel.value(n))) return true;
    return false;
  };
  if (s.game == Game::robust) {
    return exists_input([&](double delta, double a) {
      for (int j = 0; j < s.n_kappa; ++j)
        if (!input_keeps_safe(k, z, delta, a, kappa.value(j))) return false;
      return true;
    });
  }
  for (int j = 0; j < s.n_kappa; ++j)
    if (!exists_input([&](double delta, double a) { return input_keeps_safe(k, z, delta, a, kappa.value(j)); }))
      return false;
  return true;
}

}  // namespace

KernelCheck check_kernel(const Kernel& kernel) {
  const KernelSpec& s = kernel.spec;
  KernelCheck check;
  const DiscriminatingDomain dd{s.car, s.lane, s.kappa_max, s.v.end};
  const double mu_tol = s.mu.step() / 2;
  for (std::int64_t cell = 0; cell < s.cell_count(); ++cell) {
    const ReducedState<double> z = s.cell_state(cell);
    const bool safe = kernel.safe[cell] != 0;
    if (safe && !s.in_constraint_set(z.d, z.mu)) check.subset_of_constraint_set = false;
    if (safe && !has_safe_successors(kernel, z)) ++check.cells_without_successor;
    if (std::abs(z.mu) < mu_tol && dd.contains({z.d, 0.0, z.v})) {
      ++check.dd_cells;
      if (safe) ++check.dd_cells_inside;
    }
  }
  return check;
}

}  // namespace advroad
