#pragma once
// The plain discriminating-kernel sweep, written as the reference implementation
// does it: repeat full Gauss-Seidel sweeps over all cells, recomputing every
// successor with rk4_step(), until no cell changes. It defines "the same bytes"
// that the fast algorithm must reproduce. Grid values, K^0, admissibility and the
// RK4 step come from the same helpers the fast algorithm uses (kernel_grid.hpp,
// model/curvilinear.hpp), in SPEC section 4's floating-point forms. On the paper
// grid the two give the same bytes (test_kernel_full, bench_kernel), and the fast
// one the published Disc-10/100/1000.bin (the kernel.published.* tests).
#include <cstdint>
#include <vector>

#include "model/curvilinear.hpp"
#include "safeset/kernel_grid.hpp"

namespace advroad::reference {

inline bool successor_safe(const KernelSpec& spec, const std::vector<std::uint8_t>& safe, const ReducedState<double>& z,
                           double delta, double a, double kappa) {
  const std::int64_t next = spec.successor_cell(z, delta, a, kappa);
  return next >= 0 && safe[next] != 0;
}

// Does some admissible input keep the successor safe against this curvature?
inline bool some_input_safe(const KernelSpec& spec, const std::vector<std::uint8_t>& safe, const ReducedState<double>& z,
                            double kappa) {
  const Axis steer = spec.delta_axis(z.v), accel = spec.accel_axis();
  for (int m = 0; m < spec.n_delta; ++m)
    for (int n = 0; n < spec.n_accel; ++n)
      if (spec.admissible(z.v, steer.value(m), accel.value(n)) &&
          successor_safe(spec, safe, z, steer.value(m), accel.value(n), kappa))
        return true;
  return false;
}

// Robust game: does one admissible input keep every curvature's successor safe?
inline bool one_input_for_all(const KernelSpec& spec, const std::vector<std::uint8_t>& safe, const ReducedState<double>& z) {
  const Axis steer = spec.delta_axis(z.v), accel = spec.accel_axis(), kappa = spec.kappa_axis();
  for (int m = 0; m < spec.n_delta; ++m)
    for (int n = 0; n < spec.n_accel; ++n) {
      if (!spec.admissible(z.v, steer.value(m), accel.value(n))) continue;
      bool all = true;
      for (int k = 0; k < spec.n_kappa && all; ++k)
        all = successor_safe(spec, safe, z, steer.value(m), accel.value(n), kappa.value(k));
      if (all) return true;
    }
  return false;
}

inline std::vector<std::uint8_t> naive_kernel(const KernelSpec& spec, int* sweeps = nullptr) {
  std::vector<std::uint8_t> safe(static_cast<std::size_t>(spec.cell_count()));
  for (int iv = 0; iv < spec.v.n; ++iv)
    for (int imu = 0; imu < spec.mu.n; ++imu)
      for (int id = 0; id < spec.d.n; ++id)
        safe[spec.index(id, imu, iv)] = spec.in_constraint_set(spec.d.value(id), spec.mu.value(imu));
  const Axis kappa = spec.kappa_axis();
  int count = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    ++count;
    for (int iv = 0; iv < spec.v.n; ++iv)
      for (int imu = 0; imu < spec.mu.n; ++imu)
        for (int id = 0; id < spec.d.n; ++id) {
          const std::int64_t cell = spec.index(id, imu, iv);
          if (!safe[cell]) continue;
          const ReducedState<double> z{spec.d.value(id), spec.mu.value(imu), spec.v.value(iv)};
          bool holds = true;
          if (spec.game == Game::disc) {
            for (int k = 0; k < spec.n_kappa && holds; ++k) holds = some_input_safe(spec, safe, z, kappa.value(k));
          } else {
            holds = one_input_for_all(spec, safe, z);
          }
          if (!holds) {
            safe[cell] = 0;
            changed = true;
          }
        }
  }
  if (sweeps) *sweeps = count;
  return safe;
}

}  // namespace advroad::reference
