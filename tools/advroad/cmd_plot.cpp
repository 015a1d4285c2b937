// advroad plot: PNG plots of kernels (slices), networks beside grid kernels, and
// closed-loop runs (one in detail, several overlaid).
#include <fmt/format.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "model/error.hpp"
#include "plot/kernel_plots.hpp"
#include "plot/run_plots.hpp"
#include "safeset/kernel_io.hpp"
#include "safeset/nn_kernel.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;

// The output must go to an existing folder, as PNG: checked before any work.
void check_png_output(const std::string& path) {
  if (path.empty()) throw InputError("--out must name the output PNG");
  const fs::path parent = fs::absolute(path).parent_path();
  if (!fs::is_directory(parent)) throw InputError(path + ": folder " + parent.string() + " does not exist");
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".png" && ext != ".PNG") throw InputError(path + ": plots are written as PNG (use a .png name)");
}

double checked_v_slice(const Kernel& kernel, double v, const std::string& file) {
  if (std::isnan(v)) return kernel.spec.v.end / 2;
  if (!(v >= kernel.spec.v.start && v <= kernel.spec.v.end))
    throw InputError(fmt::format("--v {:g} m/s is outside the speed axis of {} [{:g}, {:g}] m/s", v, file, kernel.spec.v.start,
                                 kernel.spec.v.end));
  return v;
}

std::string kernel_summary(const Kernel& k) {
  const KernelSpec& s = k.spec;
  return fmt::format("kmax = {:g} 1/m", s.kappa_max) + ", " + game_name(s.game) + " game, " + std::to_string(s.d.n) + " x " +
         std::to_string(s.mu.n) + " x " + std::to_string(s.v.n) + " grid";
}

// --- plot kernel -----------------------------------------------------------------

struct KernelPlotOptions {
  std::string file, out, title;
  double v = std::nan("");
};

int run_kernel_plot(const KernelPlotOptions& o) {
  check_png_output(o.out);
  const Kernel kernel = read_kernel(o.file);
  const double v = checked_v_slice(kernel, o.v, o.file);
  const std::string title = !o.title.empty() ? o.title : fs::path(o.file).filename().string() + ": discriminating kernel, " + kernel_summary(kernel);
  kernel_figure(kernel, v, title).save(o.out);
  std::printf("%s\n", o.out.c_str());
  return kOk;
}

// --- plot nn ---------------------------------------------------------------------

struct NnPlotOptions {
  std::string model, kernel, out, title;
  double v = std::nan("");
};

struct Agreement {
  double accuracy = 0, false_negative = 0, false_positive = 0;  // fractions of all cells
};

// The network's verdict on every grid cell, in batches.
Agreement agreement(const Kernel& kernel, const NnKernel& net) {
  const KernelSpec& s = kernel.spec;
  const std::int64_t n = s.cell_count();
  std::int64_t fn = 0, fp = 0;
  constexpr std::int64_t kBatch = 65536;
  Eigen::Matrix<double, 4, Eigen::Dynamic> x(4, kBatch);
  for (std::int64_t start = 0; start < n; start += kBatch) {
    const std::int64_t m = std::min(kBatch, n - start);
    x.resize(4, m);
    for (std::int64_t i = 0; i < m; ++i) {
      const ReducedState<double> z = s.cell_state(start + i);
      x.col(i) << z.d, z.mu, z.v, s.kappa_max;
    }
    const Eigen::VectorXd h = net.forward_batch(x);
    for (std::int64_t i = 0; i < m; ++i) {
      const bool grid = kernel.safe[static_cast<std::size_t>(start + i)] != 0, nn = h(i) >= net.cutoff();
      fn += grid && !nn;
      fp += !grid && nn;
    }
  }
  const double total = static_cast<double>(n);
  return {1.0 - (fn + fp) / total, fn / total, fp / total};
}

int run_nn_plot(const NnPlotOptions& o) {
  check_png_output(o.out);
  if (o.kernel.empty()) throw InputError("advroad plot nn needs --kernel FILE (the grid kernel to compare with)");
  const NnKernel net = NnKernel::load(o.model);
  const Kernel kernel = read_kernel(o.kernel);
  const double v = checked_v_slice(kernel, o.v, o.kernel);
  const double kmax = kernel.spec.kappa_max;
  if (kmax < net.kmax_min() || kmax > net.kmax_max())
    std::fprintf(stderr, "advroad plot nn: warning: kmax %g of %s is outside the network's training range [%g, %g]\n", kmax,
                 o.kernel.c_str(), net.kmax_min(), net.kmax_max());
  const Agreement a = agreement(kernel, net);
  const std::string name = "network (h_nn >= " + fmt::format("{:g}", net.cutoff()) + ")";
  const std::string title = !o.title.empty()
                                ? o.title
                                : fs::path(o.model).filename().string() + " vs " + fs::path(o.kernel).filename().string() + ", " +
                                      kernel_summary(kernel) + fmt::format(": accuracy {:.2f} %", 100 * a.accuracy) +
                                      fmt::format(", fn {:.2f} %", 100 * a.false_negative) + fmt::format(", fp {:.2f} %", 100 * a.false_positive);
  const SetPredicate safe = [&](double d, double mu, double vv) { return net.is_safe(d, mu, vv, kmax); };
  compare_figure(kernel, safe, "network", v, title).save(o.out);
  std::printf("%s\naccuracy %.4f %%, false negatives %.4f %%, false positives %.4f %% of %lld cells (%s)\n", o.out.c_str(),
              100 * a.accuracy, 100 * a.false_negative, 100 * a.false_positive, static_cast<long long>(kernel.spec.cell_count()),
              name.c_str());
  return kOk;
}

// --- plot run --------------------------------------------------------------------

struct RunPlotOptions {
  std::vector<std::string> dirs;
  std::vector<std::string> labels;
  std::string out, title;
  std::string vehicle_file = default_vehicle_file();
  bool detail = false;
};

// The first value of `key` in the JSON object or in any object nested in it.
const nlohmann::json* find_key(const nlohmann::json& j, const std::string& key) {
  if (!j.is_object()) return nullptr;
  if (auto it = j.find(key); it != j.end()) return &*it;
  for (const auto& [k, v] : j.items())
    if (const nlohmann::json* found = find_key(v, key)) return found;
  return nullptr;
}

// "terminal @ horizon s" from DIR/metrics.json when it says so, else DIR's name.
std::string default_label(const fs::path& dir) {
  std::string name = fs::absolute(dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  std::ifstream in(dir / "metrics.json");
  if (!in) return name;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const nlohmann::json* terminal = find_key(j, "terminal");
    const nlohmann::json* horizon = find_key(j, "horizon_s");
    if (terminal && horizon && terminal->is_string() && horizon->is_number())
      return terminal->get<std::string>() + " @ " + fmt::format("{:g}", horizon->get<double>()) + " s";
  } catch (const nlohmann::json::exception&) {
    // A metrics file that is not JSON does not keep the log from being plotted.
  }
  return name;
}

std::vector<StepRecord> read_run(const std::string& dir) {
  const fs::path p(dir);
  if (fs::is_regular_file(p)) return read_log_csv(dir);  // a log.csv given directly
  if (!fs::is_directory(p)) throw InputError(dir + ": run folder not found");
  const fs::path log = p / "log.csv";
  if (!fs::exists(log)) throw InputError(log.string() + ": log not found (a run folder holds log.csv)");
  return read_log_csv(log.string());
}

std::string file_safe(const std::string& label) {
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return out;
}

int run_run_plot(const RunPlotOptions& o) {
  if (o.out.empty()) throw InputError("advroad plot run needs --out PREFIX (writes PREFIX_speed.png, PREFIX_lateral.png)");
  const fs::path parent = fs::absolute(o.out).parent_path();
  if (!fs::is_directory(parent)) throw InputError(o.out + ": folder " + parent.string() + " does not exist");
  if (!o.labels.empty() && o.labels.size() != o.dirs.size())
    throw InputError("--labels has " + std::to_string(o.labels.size()) + " labels for " + std::to_string(o.dirs.size()) + " runs");
  const VehicleParams car = load_vehicle(o.vehicle_file);
  std::vector<LabelledRun> runs;
  for (std::size_t i = 0; i < o.dirs.size(); ++i) {
    LabelledRun run{o.labels.empty() ? default_label(o.dirs[i]) : o.labels[i], read_run(o.dirs[i])};
    if (run.records.empty()) std::fprintf(stderr, "advroad plot run: warning: %s has no steps\n", o.dirs[i].c_str());
    runs.push_back(std::move(run));
  }
  std::vector<std::string> written = write_run_overlay(runs, car, o.out, o.title);
  if (o.detail) {
    for (const LabelledRun& run : runs) {
      const std::string dir = o.out + "_" + file_safe(run.label);
      for (const std::string& p : write_run_plots(run.records, car, dir, o.title.empty() ? run.label : o.title + ", " + run.label))
        written.push_back(p);
    }
  }
  for (const std::string& p : written) std::printf("%s\n", p.c_str());
  return kOk;
}

}  // namespace

void add_plot_command(CLI::App& app, Action& action) {
  CLI::App* plot = app.add_subcommand("plot", "Draw PNG plots of kernels, networks and closed-loop runs");
  plot->require_subcommand(1);

  auto ko = std::make_shared<KernelPlotOptions>();
  CLI::App* k = plot->add_subcommand("kernel", "Slices of a kernel: d-v at mu = 0, mu-v at d = 0, d-mu at a speed");
  k->add_option("FILE", ko->file, "Kernel file (.bin or .npy, with its .json sidecar)")->required();
  k->add_option("--out", ko->out, "Output PNG")->required();
  k->add_option("--v", ko->v, "Speed of the d-mu slice [m/s] (default: half the grid's top speed)");
  k->add_option("--title", ko->title, "Figure title (default: file and kernel parameters)");
  k->callback([ko, &action] { action = [ko] { return run_kernel_plot(*ko); }; });

  auto no = std::make_shared<NnPlotOptions>();
  CLI::App* n = plot->add_subcommand("nn", "A network's safe set (h_nn >= cutoff) beside a grid kernel of the same kmax");
  n->add_option("MODEL", no->model, "Network model file (advroad-nndk JSON)")->required();
  n->add_option("--kernel", no->kernel, "Grid kernel to compare with; its kmax is the network's input")->required();
  n->add_option("--out", no->out, "Output PNG")->required();
  n->add_option("--v", no->v, "Speed of the d-mu slice [m/s] (default: half the grid's top speed)");
  n->add_option("--title", no->title, "Figure title (default: files, kmax and agreement)");
  n->callback([no, &action] { action = [no] { return run_nn_plot(*no); }; });

  auto ro = std::make_shared<RunPlotOptions>();
  CLI::App* r = plot->add_subcommand("run", "Overlay runs (each DIR holds log.csv): speed and lateral offset over s");
  r->add_option("DIR", ro->dirs, "Run folders (or log.csv files)")->required();
  r->add_option("--labels", ro->labels, "Comma-separated labels, one per DIR (default: metrics.json's 'terminal @ horizon s', else the folder name)")
      ->delimiter(',');
  r->add_option("--out", ro->out, "Output prefix: writes PREFIX_speed.png and PREFIX_lateral.png")->required();
  r->add_option("--vehicle", ro->vehicle_file, "Vehicle parameter file (YAML), for the road bounds")->capture_default_str();
  r->add_option("--title", ro->title, "Title prefix of every figure");
  r->add_flag("--detail", ro->detail,
              "Also each run's detail plots (speed, lateral, curvature, inputs, solve time) in PREFIX_<label>/");
  r->callback([ro, &action] { action = [ro] { return run_run_plot(*ro); }; });
}

}  // namespace advroad::cli
