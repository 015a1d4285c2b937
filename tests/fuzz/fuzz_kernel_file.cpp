// Fuzz target: the kernel file loader (src/safeset/kernel_io.hpp, read_kernel).
//
// A kernel is two files, so the input is split:
//   byte 0       bit 0: the data file is FILE.npy (else FILE.bin);
//                bit 1: also read it against an expected spec (the sidecar's own
//                       spec, changed in one field by bits 2-4 when they are not 0)
//   then         the JSON sidecar FILE.json, up to the first NUL byte
//   then         the data file (for .npy its header included)
// Bad input must be an InputError. An accepted kernel must have one 0/1 byte per
// cell, a consistent safe-cell count, answer membership queries, and write and read
// back to the same kernel.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "safeset/kernel_io.hpp"

using namespace advroad;

namespace {

void check_kernel(const Kernel& k) {
  const KernelSpec& s = k.spec;
  fuzz::check(k.safe.size() == static_cast<std::size_t>(s.cell_count()), "cell count differs from the grid");
  std::int64_t safe = 0;
  for (std::uint8_t b : k.safe) {
    fuzz::check(b <= 1, "a cell byte is not 0 or 1");
    safe += b;
  }
  fuzz::check(safe == k.stats.safe_cells, "safe_cells differs from the cells");
  // Membership at the cell centres and off the grid.
  const std::int64_t cells = s.cell_count();
  for (std::int64_t c : {std::int64_t{0}, cells / 2, cells - 1}) (void)kernel_contains(k, s.cell_state(c));
  (void)kernel_contains(k, {s.d.end + 1e3, 0.0, 0.0});
  (void)kernel_contains(k, {std::nan(""), std::nan(""), std::nan("")});
  (void)describe_kernel(k);
  (void)spec_fingerprint(s);
}

KernelSpec changed(KernelSpec s, int field) {
  switch (field) {
    case 1: s.kappa_max *= 1.5; break;
    case 2: s.d.n += 1; break;
    case 3: s.game = s.game == Game::disc ? Game::robust : Game::disc; break;
    case 4: s.car.width += 0.1; break;
    case 5: s.lane.left += 0.1; break;
    case 6: s.ts *= 2; break;
    case 7: s.v.end += 1; break;
    default: break;
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::uint8_t flags = data[0];
  const std::string_view rest = bytes.substr(1);
  const std::size_t nul = rest.find('\0');
  const std::string_view sidecar = rest.substr(0, nul);
  const std::string_view cells = nul == std::string_view::npos ? std::string_view() : rest.substr(nul + 1);

  const std::string path = fuzz::scratch_file(flags & 1 ? "k.npy" : "k.bin");
  fuzz::write_file(sidecar_path(path), sidecar);
  fuzz::write_file(path, cells);

  Kernel kernel;
  if (!fuzz::accepts([&] { kernel = read_kernel(path); })) return 0;
  check_kernel(kernel);

  if (flags & 2) {
    const int field = (flags >> 2) & 7;
    const bool same = fuzz::accepts([&] { (void)read_kernel(path, changed(kernel.spec, field)); });
    if (field == 0) fuzz::check(same, "rejected against its own spec");
  }

  // Round trip through the writer, in the other format.
  const std::string copy = fuzz::scratch_file(flags & 1 ? "copy.bin" : "copy.npy");
  fuzz::check(fuzz::accepts([&] { write_kernel(kernel, copy); }), "a kernel that was read cannot be written");
  Kernel back;
  fuzz::check(fuzz::accepts([&] { back = read_kernel(copy, kernel.spec); }), "a written kernel cannot be read back");
  fuzz::check(back.safe == kernel.safe, "round trip changed the cells");
  fuzz::check(spec_fingerprint(back.spec) == spec_fingerprint(kernel.spec), "round trip changed the spec");
  return 0;
}
