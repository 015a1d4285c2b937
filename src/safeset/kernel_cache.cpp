#include "safeset/kernel_cache.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "model/error.hpp"
#include "safeset/kernel_io.hpp"

namespace advroad {
namespace {

// FNV-1a, 64 bit: stable across runs and platforms, enough to key a cache.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

// Part of every cache key: changed whenever the solver's arithmetic changes the
// bytes of a kernel for the same spec, so entries computed before are not reused.
// "spec4-fp": the floating-point forms of SPEC section 4 (the published kernels).
constexpr const char* kKernelArithmetic = "spec4-fp";

}  // namespace

std::string default_kernel_cache_dir() {
  if (const char* dir = std::getenv("ADVROAD_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/advroad/kernels";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/advroad/kernels";
  return ".advroad-cache/kernels";
}

KernelCache::KernelCache(std::string dir) : dir_(std::move(dir)) {}

std::string KernelCache::path_for(const KernelSpec& spec) const {
  return dir_ + "/" + fmt::format("kernel-{:016x}.bin", fnv1a(std::string(kKernelArithmetic) + spec_fingerprint(spec)));
}

bool KernelCache::contains(const KernelSpec& spec) const { return std::filesystem::exists(path_for(spec)); }

Kernel KernelCache::get(const KernelSpec& spec, const KernelProgress& progress) {
  const std::string path = path_for(spec);
  if (std::filesystem::exists(path) && std::filesystem::exists(sidecar_path(path))) {
    try {
      return read_kernel(path, spec);
    } catch (const InputError&) {
      // A damaged or mismatching cache entry is recomputed, never trusted.
    }
  }
  Kernel kernel = compute_kernel(spec, progress);
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw InputError(dir_ + ": cannot create the kernel cache folder: " + ec.message());
  write_kernel(kernel, path);
  return kernel;
}

}  // namespace advroad
