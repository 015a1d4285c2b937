#include "learn/kernel_set.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "model/error.hpp"
#include "safeset/kernel_cache.hpp"
#include "safeset/kernel_io.hpp"

namespace advroad::learn {
namespace {

namespace fs = std::filesystem;

KernelSpec wanted_spec(const DataConfig& data, const VehicleParams& car, double kmax, const std::array<int, 3>& grid) {
  KernelSpec spec = paper_spec(car, {data.half_width, data.half_width}, kmax, grid[0], grid[1], grid[2]);
  spec.game = data.game;
  validate(spec);
  return spec;
}

std::string describe(const Kernel& k) {
  return fmt::format("kmax {:<8g} {:3} x {:3} x {:3}, {:9} safe cells", k.spec.kappa_max, k.spec.d.n, k.spec.mu.n, k.spec.v.n,
                     static_cast<long long>(k.stats.safe_cells));
}

}  // namespace

std::string training_kernel_name(double kmax) { return "Disc-" + std::to_string(static_cast<int>(1 / kmax)) + ".bin"; }
std::string test_kernel_name(double kmax) { return "Disc-Test-" + std::to_string(static_cast<int>(1 / kmax)) + ".bin"; }

KernelSet load_kernel_set(const DataConfig& data, const std::string& dir, const VehicleParams& car,
                          const KernelSetProgress& progress) {
  KernelSet set;
  struct Job {
    double kmax;
    bool test;
  };
  std::vector<Job> jobs;
  for (double k : data.training_kmax) jobs.push_back({k, false});
  for (double k : data.test_kmax) jobs.push_back({k, true});

  if (!dir.empty()) {
    if (!fs::is_directory(dir)) throw InputError(dir + ": kernel folder not found (write one with advroad kernel --paper-set --out-dir DIR)");
    set.source = dir;
    std::optional<VehicleParams> first_car;
    std::string first_path;
    for (const Job& job : jobs) {
      const std::string path = (fs::path(dir) / (job.test ? test_kernel_name(job.kmax) : training_kernel_name(job.kmax))).string();
      if (!fs::exists(path))
        throw InputError(path + ": kernel file not found (kmax " + std::to_string(job.kmax) + " of the config's data." +
                         (job.test ? "test_kmax" : "training_kmax") + ")");
      // The sidecar's own vehicle defines the grid; everything else must match the config.
      const KernelSpec want = wanted_spec(data, read_kernel(path).spec.car, job.kmax, job.test ? data.test_grid : data.training_grid);
      Kernel k;
      try {
        k = read_kernel(path, want);
      } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + " (config data section: kmax " + std::to_string(job.kmax) + ", " +
                         (job.test ? "test_grid" : "training_grid") + ", half_width, game)");
      }
      if (first_car) {
        const VehicleParams& a = *first_car;
        const VehicleParams& b = k.spec.car;
        if (a.wheelbase != b.wheelbase || a.rear_to_centre != b.rear_to_centre || a.length != b.length || a.width != b.width ||
            a.a_comb_max != b.a_comb_max || a.delta_max != b.delta_max || a.accel_min != b.accel_min ||
            a.accel_max != b.accel_max || a.mu_max != b.mu_max || a.v_cap != b.v_cap)
          throw InputError(path + ": vehicle parameters differ from those of " + first_path + " (one network, one vehicle)");
      }
      if (!first_car) first_car = k.spec.car, first_path = path;
      if (progress) progress("read     " + describe(k) + "  " + path);
      (job.test ? set.test : set.training).push_back(std::move(k));
    }
    return set;
  }

  KernelCache cache;
  set.source = "cache " + cache.dir();
  for (const Job& job : jobs) {
    const KernelSpec spec = wanted_spec(data, car, job.kmax, job.test ? data.test_grid : data.training_grid);
    const bool cached = cache.contains(spec);
    const auto t0 = std::chrono::steady_clock::now();
    Kernel k = cache.get(spec);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (progress) {
      progress(std::string(cached ? "cached   " : "computed ") + describe(k) + fmt::format("  ({:.1f} s)", s));
    }
    (job.test ? set.test : set.training).push_back(std::move(k));
  }
  return set;
}

}  // namespace advroad::learn
