// advroad kernel: compute discriminating kernels on a grid and write them in the
// reference layout (.bin) or as NumPy arrays (.npy), each with a JSON sidecar.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli_common.hpp"
#include "model/error.hpp"
#include "safeset/kernel_io.hpp"
#include "safeset/kernel_properties.hpp"
#include "safeset/kernel_solver.hpp"

namespace advroad::cli {
namespace {

struct KernelOptions {
  double kappa_max = 0.0;
  std::string vehicle_file = default_vehicle_file();
  double half_width = 1.25;
  std::string grid = "101,81,135";
  std::string game = "disc";
  double ts = 0.2;
  std::string out;
  bool paper_set = false;
  std::string out_dir;
  bool check = false;
};

KernelSpec make_spec(const KernelOptions& o, double kappa_max, std::array<int, 3> n) {
  const VehicleParams car = load_vehicle(o.vehicle_file);
  if (!std::isfinite(o.half_width)) throw InputError("--half-width must be a finite number of metres, got " + std::to_string(o.half_width));
  if (!(o.ts > 0) || !std::isfinite(o.ts)) throw InputError("--ts must be a positive number of seconds, got " + std::to_string(o.ts));
  if (!(o.half_width > car.half_width()))
    throw InputError("--half-width " + std::to_string(o.half_width) + " m is narrower than the car's half-width " +
                     std::to_string(car.half_width()) + " m");
  KernelSpec spec = paper_spec(car, {o.half_width, o.half_width}, kappa_max, n[0], n[1], n[2]);
  spec.game = parse_game(o.game);
  spec.ts = o.ts;
  validate(spec);
  return spec;
}

// A live pass counter on a terminal; nothing per pass in a log.
KernelProgress pass_progress() {
  if (!stderr_is_terminal()) return {};
  return [](int pass, std::int64_t safe) {
    std::fprintf(stderr, "\r  pass %d: %lld safe cells   ", pass, static_cast<long long>(safe));
    std::fflush(stderr);
  };
}

void report(const Kernel& kernel, const std::string& path) {
  if (stderr_is_terminal()) std::fprintf(stderr, "\r%60s\r", "");
  std::fprintf(stderr, "kmax %-8g %3d passes %9lld safe cells %8.2f s -> %s\n", kernel.spec.kappa_max, kernel.stats.passes,
               static_cast<long long>(kernel.stats.safe_cells), kernel.stats.seconds, path.c_str());
}

int run_single(const KernelOptions& o) {
  if (o.out.empty()) throw InputError("advroad kernel needs --out FILE (.bin or .npy), or --paper-set --out-dir DIR");
  if (!(o.kappa_max > 0) || !std::isfinite(o.kappa_max))
    throw InputError("--kappa-max must be given and positive (got " + std::to_string(o.kappa_max) + ")");
  const KernelSpec spec = make_spec(o, o.kappa_max, parse_grid(o.grid));
  // Check the output location before minutes of work.
  const std::string ext = std::filesystem::path(o.out).extension().string();
  if (ext != ".bin" && ext != ".npy") throw InputError(o.out + ": unknown kernel format '" + ext + "' (use .bin or .npy)");
  const std::filesystem::path parent = std::filesystem::absolute(o.out).parent_path();
  if (!std::filesystem::is_directory(parent)) throw InputError(o.out + ": folder " + parent.string() + " does not exist");
  const Kernel kernel = compute_kernel(spec, pass_progress());
  write_kernel(kernel, o.out);
  report(kernel, o.out);
  std::printf("%s", describe_kernel(kernel).c_str());
  if (o.check) {
    const KernelCheck check = check_kernel(kernel);
    std::printf("check        subset of K^0: %s; cells without a safe successor: %lld; Z_DD grid cells inside: %lld / %lld\n",
                check.subset_of_constraint_set ? "yes" : "NO", static_cast<long long>(check.cells_without_successor),
                static_cast<long long>(check.dd_cells_inside), static_cast<long long>(check.dd_cells));
    if (!check.subset_of_constraint_set || check.cells_without_successor > 0) return kFailed;
  }
  return kOk;
}

// The 13 training kernels on the paper grid and the 2 test kernels on the grid with
// twice the points per axis, named as the reference does.
int run_paper_set(const KernelOptions& o) {
  if (o.out_dir.empty()) throw InputError("--paper-set needs --out-dir DIR");
  prepare_output_folder(o.out_dir);
  const double training[] = {0.1, 0.05, 0.04, 0.03, 0.02, 0.01, 0.005, 0.004, 0.003, 0.002, 0.0015, 0.00125, 0.001};
  const double test[] = {0.015, 0.0035};
  struct Job {
    double kmax;
    std::array<int, 3> grid;
    std::string name;
  };
  std::vector<Job> jobs;
  for (double k : training) jobs.push_back({k, {101, 81, 135}, "Disc-" + std::to_string(int(1 / k)) + ".bin"});
  for (double k : test) jobs.push_back({k, {201, 161, 270}, "Disc-Test-" + std::to_string(int(1 / k)) + ".bin"});
  for (const Job& job : jobs) make_spec(o, job.kmax, job.grid);  // every value checked before any work
  double total = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Kernel kernel = compute_kernel(make_spec(o, jobs[i].kmax, jobs[i].grid), pass_progress());
    const std::string path = (std::filesystem::path(o.out_dir) / jobs[i].name).string();
    write_kernel(kernel, path);
    std::fprintf(stderr, "[%2zu/%zu] ", i + 1, jobs.size());
    report(kernel, path);
    total += kernel.stats.seconds;
  }
  std::printf("%zu kernels in %s, %.1f s of computation\n", jobs.size(), o.out_dir.c_str(), total);
  return kOk;
}

}  // namespace

void add_kernel_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<KernelOptions>();
  CLI::App* cmd = app.add_subcommand("kernel", "Compute a discriminating kernel (SPEC section 4) and write it with a JSON sidecar");
  cmd->add_option("--kappa-max", options->kappa_max, "Largest road curvature the adversary may use [1/m]");
  cmd->add_option("--vehicle", options->vehicle_file, "Vehicle parameter file (YAML)")->capture_default_str();
  cmd->add_option("--half-width", options->half_width, "Lane half-width each side [m]")->capture_default_str();
  cmd->add_option("--grid", options->grid, "Grid points ND,NMU,NV")->capture_default_str();
  cmd->add_option("--game", options->game, "disc (road plays first) or robust (controller plays first)")->capture_default_str();
  cmd->add_option("--ts", options->ts, "Sampling time of the RK4 step [s]")->capture_default_str();
  cmd->add_option("--out", options->out, "Output kernel file: FILE.bin (reference layout) or FILE.npy");
  cmd->add_flag("--paper-set", options->paper_set, "The paper's 13 training and 2 test kernels");
  cmd->add_option("--out-dir", options->out_dir, "Output folder for --paper-set");
  cmd->add_flag("--check", options->check, "Verify the kernel is a fixed point inside K^0 after computing it");
  cmd->callback([options, &action] {
    action = [options] { return options->paper_set ? run_paper_set(*options) : run_single(*options); };
  });
}

}  // namespace advroad::cli
