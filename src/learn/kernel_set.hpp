#pragma once
// The kernels an NNDK learns from: the training kernels and the (finer) test kernels
// of config/nn.yaml's data section, read from a folder written by
// `advroad kernel --paper-set` or computed through the kernel cache.
#include <functional>
#include <string>
#include <vector>

#include "learn/nn_config.hpp"
#include "safeset/kernel_solver.hpp"

namespace advroad::learn {

struct KernelSet {
  std::vector<Kernel> training;  // in data.training_kmax order
  std::vector<Kernel> test;      // in data.test_kmax order
  std::string source;            // the folder, or "cache DIR"
};

// Reference file names: Disc-<int(1/kmax)>.bin and Disc-Test-<int(1/kmax)>.bin.
std::string training_kernel_name(double kmax);
std::string test_kernel_name(double kmax);

// One line per kernel read or computed.
using KernelSetProgress = std::function<void(const std::string& line)>;

// With a folder: reads every kernel there (with its JSON sidecar) and checks kmax,
// grid, game and lane half-width against the config and that all share one vehicle;
// without: takes them from KernelCache (computing what is missing) for `car`.
// InputError names the file and the mismatch.
KernelSet load_kernel_set(const DataConfig& data, const std::string& kernels_dir, const VehicleParams& car,
                          const KernelSetProgress& progress = {});

}  // namespace advroad::learn
