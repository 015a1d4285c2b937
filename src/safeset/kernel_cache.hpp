#pragma once
// The controller asks for "the kernel for these vehicle parameters, half-width and
// kmax"; it is computed once and kept under a cache folder, keyed by a hash of every
// parameter. (`advroad kernel --out` always computes afresh.)
#include <string>

#include "safeset/kernel_solver.hpp"

namespace advroad {

// $ADVROAD_CACHE_DIR, else $XDG_CACHE_HOME/advroad/kernels, else ~/.cache/advroad/kernels.
std::string default_kernel_cache_dir();

class KernelCache {
 public:
  explicit KernelCache(std::string dir = default_kernel_cache_dir());

  // Loads the cached kernel for spec, or computes, stores and returns it.
  Kernel get(const KernelSpec& spec, const KernelProgress& progress = {});
  // Where the kernel for spec is (or would be) kept.
  std::string path_for(const KernelSpec& spec) const;
  bool contains(const KernelSpec& spec) const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

}  // namespace advroad
