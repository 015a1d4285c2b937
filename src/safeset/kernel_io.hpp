#pragma once
// Kernel files: the reference layout (FILE.bin: one byte 0/1 per cell, d fastest,
// then mu, then v; what the authors' own loader reads) or NumPy (FILE.npy: bool
// array of shape (NV, NMU, ND)), each with a JSON sidecar FILE.json holding the
// grid, kmax, game, vehicle, lane and compute statistics.
#include <optional>
#include <string>

#include "safeset/kernel_solver.hpp"

namespace advroad {

// The sidecar path: the same name with .json in place of the extension.
std::string sidecar_path(const std::string& kernel_path);

// Writes the kernel (format from the extension: .bin or .npy) and its sidecar.
// Throws InputError for an unknown extension or an unwritable path.
void write_kernel(const Kernel& kernel, const std::string& path);

// Reads a kernel and its sidecar, checking the file size against the grid. With
// `expected`, also checks every parameter against it; a mismatch is an InputError
// naming the file and the parameter.
Kernel read_kernel(const std::string& path, const std::optional<KernelSpec>& expected = std::nullopt);

// Membership of a continuous state: the nearest cell, false off the grid.
bool kernel_contains(const Kernel& kernel, const ReducedState<double>& z);

// A one-line-per-fact human description (cells, safe fraction, top safe speed...).
std::string describe_kernel(const Kernel& kernel);

// Canonical text of every parameter that determines a kernel (the cache key).
std::string spec_fingerprint(const KernelSpec& spec);

}  // namespace advroad
