#include "safeset/kernel_io.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "model/error.hpp"
#include "safeset/file_support.hpp"

namespace advroad {
namespace {

using file_support::read_all;
using file_support::vehicle_json;

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kFormat = "advroad-kernel";
constexpr int kVersion = 1;

json axis_json(const Axis& a) { return {{"start", a.start}, {"end", a.end}, {"n", a.n}}; }

// An integer of the sidecar: a JSON integer within [lo, hi], lo <= 0 <= hi.
// (get<int>() would turn 3.5 into 3, 1e20 into undefined behaviour, and wrap a
// 64-bit value.) `key` names it in the error.
std::int64_t integer_at(const json& obj, const char* name, const std::string& key, std::int64_t lo, std::int64_t hi,
                        const std::string& side) {
  const json& v = obj.at(name);
  if (!v.is_number_integer()) throw InputError(side + ": '" + key + "' must be an integer, got " + v.dump());
  const bool fits = v.is_number_unsigned() ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                                           : v.get<std::int64_t>() >= lo && v.get<std::int64_t>() <= hi;
  if (!fits) throw InputError(side + ": '" + key + "' is " + v.dump() + ", out of range");
  return v.get<std::int64_t>();
}

int int_at(const json& obj, const char* name, const std::string& key, const std::string& side) {
  constexpr std::int64_t lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  return static_cast<int>(integer_at(obj, name, key, lo, hi, side));
}

Axis axis_from(const json& j, const std::string& key, const std::string& side) {
  return {j.at("start").get<double>(), j.at("end").get<double>(), int_at(j, "n", key + ".n", side)};
}

VehicleParams vehicle_from(const json& j) {
  VehicleParams p;
  p.wheelbase = j.at("wheelbase");
  p.rear_to_centre = j.at("rear_to_centre");
  p.length = j.at("length");
  p.width = j.at("width");
  p.a_comb_max = j.at("a_comb_max");
  p.delta_max = j.at("delta_max");
  p.accel_min = j.at("accel_min");
  p.accel_max = j.at("accel_max");
  p.mu_max = j.at("mu_max");
  p.v_cap = j.at("v_cap");
  return p;
}

json sidecar_json(const Kernel& k, const std::string& data_file) {
  const KernelSpec& s = k.spec;
  return {{"format", kFormat},
          {"version", kVersion},
          {"data_file", fs::path(data_file).filename().string()},
          {"layout", "one byte per cell (0 unsafe, 1 safe); d fastest, then mu, then v"},
          {"kappa_max", s.kappa_max},
          {"game", game_name(s.game)},
          {"ts", s.ts},
          {"grid",
           {{"d", axis_json(s.d)},
            {"mu", axis_json(s.mu)},
            {"v", axis_json(s.v)},
            {"n_kappa", s.n_kappa},
            {"n_delta", s.n_delta},
            {"n_accel", s.n_accel}}},
          {"lane", {{"left", s.lane.left}, {"right", s.lane.right}}},
          {"vehicle", vehicle_json(s.car)},
          {"stats",
           {{"passes", k.stats.passes},
            {"successor_evaluations", k.stats.successor_evaluations},
            {"safe_cells", k.stats.safe_cells},
            {"constraint_cells", k.stats.constraint_cells},
            {"cells", s.cell_count()},
            {"seconds", k.stats.seconds}}}};
}

KernelSpec spec_from(const json& j, const std::string& side) {
  KernelSpec s;
  s.kappa_max = j.at("kappa_max");
  s.game = parse_game(j.at("game").get<std::string>());
  s.ts = j.at("ts");
  const json& g = j.at("grid");
  s.d = axis_from(g.at("d"), "grid.d", side);
  s.mu = axis_from(g.at("mu"), "grid.mu", side);
  s.v = axis_from(g.at("v"), "grid.v", side);
  s.n_kappa = int_at(g, "n_kappa", "grid.n_kappa", side);
  s.n_delta = int_at(g, "n_delta", "grid.n_delta", side);
  s.n_accel = int_at(g, "n_accel", "grid.n_accel", side);
  s.lane = {j.at("lane").at("left"), j.at("lane").at("right")};
  s.car = vehicle_from(j.at("vehicle"));
  return s;
}

std::string extension(const std::string& path) { return fs::path(path).extension().string(); }

std::string npy_header(const KernelSpec& s) {
  std::ostringstream dict;
  dict << "{'descr': '|b1', 'fortran_order': False, 'shape': (" << s.v.n << ", " << s.mu.n << ", " << s.d.n << "), }";
  std::string header = dict.str();
  // Magic (6) + version (2) + length (2) + header + '\n' must be a multiple of 64.
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  return out + header;
}

// Written under a temporary name and renamed, so a reader (or a parallel run
// filling the same cache entry) never sees half a file.
void write_file(const std::string& path, const std::string& prefix, const std::vector<std::uint8_t>& bytes) {
  const std::string tmp = path + ".partial-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path + ": cannot be written");
    out.write(prefix.data(), static_cast<std::streamsize>(prefix.size()));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw InputError(path + ": write failed");
  }
  fs::rename(tmp, path);
}

void expect_same(const std::string& path, const std::string& what, double found, double wanted) {
  if (found != wanted && !(std::abs(found - wanted) <= 1e-12 * std::max(1.0, std::abs(wanted)))) {
    std::ostringstream msg;
    msg << sidecar_path(path) << ": " << what << " is " << found << ", expected " << wanted;
    throw InputError(msg.str());
  }
}

void check_against(const std::string& path, const KernelSpec& got, const KernelSpec& want) {
  expect_same(path, "kappa_max", got.kappa_max, want.kappa_max);
  expect_same(path, "ts", got.ts, want.ts);
  if (got.game != want.game)
    throw InputError(sidecar_path(path) + ": game is " + game_name(got.game) + ", expected " + game_name(want.game));
  const std::pair<const char*, std::pair<const Axis*, const Axis*>> axes[] = {
      {"d", {&got.d, &want.d}}, {"mu", {&got.mu, &want.mu}}, {"v", {&got.v, &want.v}}};
  for (const auto& [name, pair] : axes) {
    expect_same(path, std::string("grid.") + name + ".n", pair.first->n, pair.second->n);
    expect_same(path, std::string("grid.") + name + ".start", pair.first->start, pair.second->start);
    expect_same(path, std::string("grid.") + name + ".end", pair.first->end, pair.second->end);
  }
  expect_same(path, "grid.n_kappa", got.n_kappa, want.n_kappa);
  expect_same(path, "grid.n_delta", got.n_delta, want.n_delta);
  expect_same(path, "grid.n_accel", got.n_accel, want.n_accel);
  expect_same(path, "lane.left", got.lane.left, want.lane.left);
  expect_same(path, "lane.right", got.lane.right, want.lane.right);
  if (vehicle_json(got.car) != vehicle_json(want.car)) throw InputError(sidecar_path(path) + ": vehicle parameters differ from the requested ones");
}

}  // namespace

std::string sidecar_path(const std::string& kernel_path) { return fs::path(kernel_path).replace_extension(".json").string(); }

void write_kernel(const Kernel& kernel, const std::string& path) {
  const std::string ext = extension(path);
  if (ext != ".bin" && ext != ".npy") throw InputError(path + ": unknown kernel format '" + ext + "' (use .bin or .npy)");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent)) throw InputError(path + ": folder " + parent.string() + " does not exist");
  // Sidecar first: a data file is only ever seen with its description beside it.
  write_file(sidecar_path(path), sidecar_json(kernel, path).dump(2) + "\n", {});
  write_file(path, ext == ".npy" ? npy_header(kernel.spec) : std::string(), kernel.safe);
}

Kernel read_kernel(const std::string& path, const std::optional<KernelSpec>& expected) {
  const std::string ext = extension(path);
  if (ext != ".bin" && ext != ".npy") throw InputError(path + ": unknown kernel format '" + ext + "' (use .bin or .npy)");
  if (!fs::exists(path)) throw InputError(path + ": kernel file not found");
  const std::string side = sidecar_path(path);
  if (!fs::exists(side)) throw InputError(side + ": sidecar not found (every kernel file needs its .json)");
  Kernel kernel;
  try {
    const json j = json::parse(read_all(side));
    if (j.at("format") != kFormat) throw InputError(side + ": not an advroad kernel sidecar");
    if (!j.at("version").is_number_integer() || j.at("version") != kVersion)
      throw InputError(side + ": sidecar version " + j.at("version").dump() + " is not supported (expected " +
                       std::to_string(kVersion) + ")");
    kernel.spec = spec_from(j, side);
    // Statistics are informative, so optional; present, they must be counts.
    const json& st = j.at("stats");
    const auto count = [&](const char* name, std::int64_t hi) {
      return st.contains(name) ? integer_at(st, name, std::string("stats.") + name, 0, hi, side) : 0;
    };
    kernel.stats.passes = static_cast<int>(count("passes", std::numeric_limits<int>::max()));
    kernel.stats.successor_evaluations = count("successor_evaluations", std::numeric_limits<std::int64_t>::max());
    kernel.stats.constraint_cells = count("constraint_cells", std::numeric_limits<std::int64_t>::max());
    kernel.stats.seconds = st.value("seconds", 0.0);
  } catch (const json::exception& e) {
    throw InputError(side + ": malformed sidecar: " + e.what());
  }
  try {
    validate(kernel.spec);
  } catch (const InputError& e) {
    throw InputError(side + ": " + e.what());
  }
  if (expected) check_against(path, kernel.spec, *expected);
  const std::string data = read_all(path);
  std::size_t offset = 0;
  if (ext == ".npy") {
    const std::string header = npy_header(kernel.spec);
    if (data.compare(0, header.size(), header) != 0) throw InputError(path + ": NumPy header does not match the sidecar's grid");
    offset = header.size();
  }
  const std::size_t cells = static_cast<std::size_t>(kernel.spec.cell_count());
  if (data.size() != offset + cells) {
    throw InputError(path + ": " + std::to_string(data.size() - std::min(data.size(), offset)) + " cell bytes, the sidecar's grid has " +
                     std::to_string(cells) + (data.size() < offset + cells ? " (truncated file?)" : ""));
  }
  kernel.safe.assign(data.begin() + static_cast<std::ptrdiff_t>(offset), data.end());
  for (std::uint8_t b : kernel.safe) {
    if (b > 1) throw InputError(path + ": cell bytes must be 0 or 1");
    kernel.stats.safe_cells += b;
  }
  return kernel;
}

bool kernel_contains(const Kernel& kernel, const ReducedState<double>& z) {
  const KernelSpec& s = kernel.spec;
  const int id = s.d.nearest(z.d), imu = s.mu.nearest(z.mu), iv = s.v.nearest(z.v);
  if (id < 0 || imu < 0 || iv < 0) return false;
  return kernel.safe[static_cast<std::size_t>(s.index(id, imu, iv))] != 0;
}

std::string describe_kernel(const Kernel& k) {
  const KernelSpec& s = k.spec;
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(4);
  out << "kappa_max    " << s.kappa_max << " 1/m (radius " << 1.0 / s.kappa_max << " m), game " << game_name(s.game) << "\n";
  out << "grid         d " << s.d.n << " x mu " << s.mu.n << " x v " << s.v.n << " = " << s.cell_count() << " cells; d in ["
      << s.d.start << ", " << s.d.end << "], mu in [" << s.mu.start << ", " << s.mu.end << "], v in [" << s.v.start << ", "
      << s.v.end << "]\n";
  std::int64_t safe = 0;
  for (std::uint8_t b : k.safe) safe += b;
  out.precision(2);
  out << "safe cells   " << safe << " (" << 100.0 * safe / s.cell_count() << " % of the grid";
  if (k.stats.constraint_cells > 0) out << ", " << 100.0 * safe / k.stats.constraint_cells << " % of K^0";
  out << ")\n";
  // Top safe speed on the path centre, heading aligned: what the controller may use.
  const int id0 = s.d.nearest(0.0), imu0 = s.mu.nearest(0.0);
  double top = -1;
  for (int iv = 0; iv < s.v.n; ++iv)
    if (id0 >= 0 && imu0 >= 0 && k.safe[s.index(id0, imu0, iv)]) top = s.v.value(iv);
  out << "top speed    " << top << " m/s at d = 0, mu = 0 (grid top " << s.v.end << " m/s)\n";
  if (k.stats.passes > 0)
    out << "computed in  " << k.stats.seconds << " s, " << k.stats.passes << " passes, " << k.stats.successor_evaluations
        << " successor evaluations\n";
  return out.str();
}

std::string spec_fingerprint(const KernelSpec& spec) {
  Kernel empty;
  empty.spec = spec;
  json j = sidecar_json(empty, "");
  j.erase("stats");
  j.erase("data_file");
  return j.dump();
}

}  // namespace advroad
