// advroad nn-certify: the network's set {h_nn >= c} against grid kernels at kmax values
// it was not trained on, at the car's a_max and at the controller's planning margin;
// aggregate false positives / negatives and false positives on the network's boundary
// h_nn = c (safeset/nn_certify.hpp). Kernels come through the kernel cache.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "cli_common.hpp"
#include "model/error.hpp"
#include "mpc/mpc_config.hpp"
#include "plot/figure.hpp"
#include "safeset/kernel_cache.hpp"
#include "safeset/nn_certify.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct CertifyOptions {
  std::string model, out;
  int kmax_count = 20;
  std::string grid;  // empty: the model's training grid
  int refine = 1;
  int bisection_steps = 12;
  std::string config = default_mpc_file();
  double margin = std::nan("");  // NaN: planning_accel_fraction of --config
};

// The training kernels' kmax as the model's training record states them (empty when
// it does not).
std::vector<double> training_kmax(const NnModel& m) {
  try {
    const nlohmann::json t = nlohmann::json::parse(m.training_json);
    const nlohmann::json* list = &t;
    for (const char* key : {"config", "data", "training_kmax"}) {
      if (!list->is_object() || !list->contains(key)) return {};
      list = &list->at(key);
    }
    return list->get<std::vector<double>>();
  } catch (const nlohmann::json::exception&) {
    return {};
  }
}

// n kmax values geometrically spread over [lo, hi] (the midpoints of n equal steps in
// log kmax); one within 1 % of a training kmax is moved 3 % up, so that every value is
// unseen.
std::vector<double> unseen_kmax(int n, double lo, double hi, const std::vector<double>& trained) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    double k = lo * std::pow(hi / lo, (i + 0.5) / n);
    for (double t : trained)
      if (std::abs(k - t) <= 0.01 * t) k *= 1.03;
    out.push_back(k);
  }
  return out;
}

KernelSpec certify_spec(const NnModel& m, double kmax, double accel_fraction, const std::array<int, 3>& grid) {
  VehicleParams car = m.car;
  car.a_comb_max *= accel_fraction;
  KernelSpec spec = paper_spec(car, m.lane, kmax, grid[0], grid[1], grid[2]);
  spec.game = parse_game(m.game);
  spec.ts = m.kernel_ts;
  validate(spec);
  return spec;
}

double percent(std::int64_t part, std::int64_t whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

ordered_json result_json(const NnCertification& c, double kernel_seconds) {
  ordered_json worst = nullptr;
  if (c.has_worst)
    worst = {{"d", c.worst.d}, {"mu", c.worst.mu}, {"v", c.worst.v}, {"cells_to_safe", c.worst.cells_to_safe},
             {"v_excess_mps", c.worst.v_excess < 0 ? ordered_json(nullptr) : ordered_json(c.worst.v_excess)}};
  return {{"kmax", c.kmax},
          {"accel_fraction", c.accel_fraction},
          {"cells", c.cells},
          {"safe_cells", c.safe_cells},
          {"false_positive", c.false_positive},
          {"false_negative", c.false_negative},
          {"false_positive_rate", static_cast<double>(c.false_positive) / c.cells},
          {"false_negative_rate", static_cast<double>(c.false_negative) / c.cells},
          {"boundary",
           {{"lattice", c.lattice},
            {"samples", c.boundary_samples},
            {"false_positive", c.boundary_false_positive},
            {"false_positive_rate", c.boundary_samples > 0 ? static_cast<double>(c.boundary_false_positive) / c.boundary_samples : 0.0},
            {"beyond_grid", c.boundary_beyond_grid},
            {"beyond_grid_rate", c.boundary_samples > 0 ? static_cast<double>(c.boundary_beyond_grid) / c.boundary_samples : 0.0},
            {"false_positive_by_cells_to_safe", c.boundary_fp_by_cells},
            {"worst", worst}}},
          {"kernel_seconds", kernel_seconds},
          {"certify_seconds", c.seconds}};
}

std::string worst_text(const NnCertification& c) {
  if (!c.has_worst) return "-";
  const std::string cells = c.worst.cells_to_safe > kMaxCellDistance ? fmt::format(">{}", kMaxCellDistance)
                                                                     : std::to_string(c.worst.cells_to_safe);
  const std::string excess = c.worst.v_excess < 0 ? "no safe v below" : fmt::format("+{:.2f} m/s", c.worst.v_excess);
  return fmt::format("{} cell(s), {} at ({:.3f}, {:.3f}, {:.2f})", cells, excess, c.worst.d, c.worst.mu, c.worst.v);
}

std::string table_markdown(const std::vector<NnCertification>& results) {
  std::string md =
      "| kmax [1/m] | a_max fraction | cells | kernel safe | fp % | fn % | boundary samples | boundary fp % (nearest cell) | "
      "boundary fp beyond the grid | worst boundary fp (cells to the kernel, speed excess, at (d, mu, v)) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const NnCertification& c : results)
    md += fmt::format("| {:.5g} | {:g} | {} | {} | {:.3f} | {:.3f} | {} | {:.2f} | {} ({:.3f} %) | {} |\n", c.kmax, c.accel_fraction,
                      c.cells, c.safe_cells, percent(c.false_positive, c.cells), percent(c.false_negative, c.cells),
                      c.boundary_samples, percent(c.boundary_false_positive, c.boundary_samples), c.boundary_beyond_grid,
                      percent(c.boundary_beyond_grid, c.boundary_samples), worst_text(c));
  return md;
}

void plot_results(const std::vector<NnCertification>& results, const std::vector<double>& fractions, const std::string& title,
                  const std::string& path) {
  plot::Figure fig(1100, 650);
  fig.title(title);
  plot::Axes& ax = fig.axes();
  ax.xlabel("log10 kmax [1/m]").ylabel("false positives [%]").legend(plot::LegendLoc::above);
  int colour = 0;
  for (double f : fractions) {
    std::vector<double> x, aggregate, boundary;
    for (const NnCertification& c : results) {
      if (c.accel_fraction != f) continue;
      x.push_back(std::log10(c.kmax));
      aggregate.push_back(percent(c.false_positive, c.cells));
      boundary.push_back(percent(c.boundary_beyond_grid, c.boundary_samples));
    }
    const std::string at = fmt::format("{:g} a_max", f);
    plot::Style b;
    b.color = plot::colors::cycle(colour);
    b.marker = plot::Marker::circle;
    b.label = "on the boundary h_nn = c, beyond the grid, " + at;
    ax.plot(x, boundary, b);
    plot::Style a = b;
    a.line = plot::LineStyle::dashed;
    a.marker = plot::Marker::square;
    a.label = "of all grid cells, " + at;
    ax.plot(x, aggregate, a);
    ++colour;
  }
  ax.ylim(0.0, plot::kAuto);
  fig.save(path);
}

int run_certify(const CertifyOptions& o) {
  // Every input checked before any work.
  const NnKernel net = NnKernel::load(o.model);
  const NnModel& m = net.model();
  if (o.kmax_count < 1 || o.kmax_count > 200) throw InputError(fmt::format("--kmax-count must be 1 to 200, got {}", o.kmax_count));
  const std::array<int, 3> grid = o.grid.empty() ? m.training_grid : parse_grid(o.grid);
  double margin = o.margin;
  if (std::isnan(margin)) margin = load_mpc_config(o.config).planning_accel_fraction;
  if (!(margin > 0 && margin <= 1)) throw InputError(fmt::format("--margin must be in (0, 1], got {:g}", margin));
  const NnSampling sampling{o.refine, o.bisection_steps};
  if (sampling.refine < 1 || sampling.refine > 8) throw InputError(fmt::format("--refine must be 1 to 8, got {}", o.refine));
  if (sampling.bisection_steps < 1 || sampling.bisection_steps > 60)
    throw InputError(fmt::format("--bisection-steps must be 1 to 60, got {}", o.bisection_steps));
  const std::vector<double> trained = training_kmax(m);
  const std::vector<double> kmaxes = unseen_kmax(o.kmax_count, m.kmax_min, m.kmax_max, trained);
  std::vector<double> fractions{1.0};
  if (margin < 1.0) fractions.push_back(margin);
  for (double k : kmaxes)
    for (double f : fractions) certify_spec(m, k, f, grid);
  prepare_output_folder(o.out);

  KernelCache cache;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<NnCertification> results;
  ordered_json entries = ordered_json::array();
  const std::size_t jobs = kmaxes.size() * fractions.size();
  for (double k : kmaxes) {
    for (double f : fractions) {
      const KernelSpec spec = certify_spec(m, k, f, grid);
      const bool cached = cache.contains(spec);
      const auto tk = std::chrono::steady_clock::now();
      const Kernel kernel = cache.get(spec);
      const double kernel_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tk).count();
      results.push_back(certify_network(net, kernel, f, sampling));
      const NnCertification& c = results.back();
      entries.push_back(result_json(c, kernel_seconds));
      std::fprintf(stderr,
                   "[%2zu/%zu] kmax %.5g, %.2g a_max: kernel %s %.1f s; fp %.3f %%, fn %.3f %% of %lld cells; boundary %lld "
                   "samples, fp %.1f %% (nearest cell), %lld beyond the grid; %.1f s\n",
                   results.size(), jobs, k, f, cached ? "cached" : "computed", kernel_seconds, percent(c.false_positive, c.cells),
                   percent(c.false_negative, c.cells), static_cast<long long>(c.cells), static_cast<long long>(c.boundary_samples),
                   percent(c.boundary_false_positive, c.boundary_samples), static_cast<long long>(c.boundary_beyond_grid), c.seconds);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  ordered_json summary = ordered_json::array();
  for (double f : fractions) {
    std::int64_t cells = 0, fp = 0, fn = 0, samples = 0, bfp = 0, beyond = 0;
    for (const NnCertification& c : results) {
      if (c.accel_fraction != f) continue;
      cells += c.cells, fp += c.false_positive, fn += c.false_negative;
      samples += c.boundary_samples, bfp += c.boundary_false_positive, beyond += c.boundary_beyond_grid;
    }
    summary.push_back({{"accel_fraction", f}, {"cells", cells}, {"false_positive_rate", static_cast<double>(fp) / cells},
                       {"false_negative_rate", static_cast<double>(fn) / cells}, {"boundary_samples", samples},
                       {"boundary_false_positive", bfp},
                       {"boundary_false_positive_rate", samples > 0 ? static_cast<double>(bfp) / samples : 0.0},
                       {"boundary_beyond_grid", beyond},
                       {"boundary_beyond_grid_rate", samples > 0 ? static_cast<double>(beyond) / samples : 0.0}});
  }
  ordered_json doc;
  doc["model"] = o.model;
  doc["cutoff"] = m.cutoff;
  doc["kmax_range"] = {m.kmax_min, m.kmax_max};
  doc["d_range"] = {m.d_min, m.d_max};
  doc["training_kmax"] = trained;
  doc["grid"] = grid;
  doc["planning_accel_fraction"] = margin;
  doc["sampling"] = {{"refine", sampling.refine}, {"bisection_steps", sampling.bisection_steps}};
  doc["definitions"] =
      "fp = cells the network accepts (h_nn >= cutoff, at v / sqrt(accel_fraction)) that the grid kernel (computed "
      "with accel_fraction a_max) does not hold; fn = the converse; rates are fractions of all cells. Boundary: "
      "sign changes of h_nn - cutoff along every edge of a lattice refining the kernel grid `refine` times per axis, "
      "bisected `bisection_steps` times, the safe end kept; a boundary fp is a sample whose nearest kernel cell is "
      "unsafe, beyond_grid when none of the 8 grid points around it is safe; cells_to_safe: L-inf index distance to the nearest safe cell (up to 4, 5 = farther); v_excess: speed "
      "above the highest safe cell of its (d, mu) column (null: none below). See docs/nndk.md.";
  doc["results"] = entries;
  doc["summary"] = summary;
  doc["seconds"] = seconds;

  const fs::path dir(o.out);
  const std::string title = fmt::format("{}: false positives at {} unseen kmax, grid {}x{}x{}", fs::path(o.model).filename().string(),
                                        kmaxes.size(), grid[0], grid[1], grid[2]);
  {
    std::ofstream json(dir / "certify.json");
    json << doc.dump(2) << '\n';
    std::ofstream md(dir / "certify.md");
    md << "# " << title << "\n\n" << table_markdown(results);
    if (!json || !md) throw InputError(o.out + ": write failed");
  }
  plot_results(results, fractions, title, (dir / "certify.png").string());
  for (const auto& s : summary)
    std::printf("%g a_max: fp %.4f %%, fn %.4f %% of %lld cells; boundary: %lld samples, fp %.2f %% (nearest cell), %lld "
                "beyond the grid (%.4f %%)\n",
                s["accel_fraction"].get<double>(), 100 * s["false_positive_rate"].get<double>(),
                100 * s["false_negative_rate"].get<double>(), static_cast<long long>(s["cells"].get<std::int64_t>()),
                static_cast<long long>(s["boundary_samples"].get<std::int64_t>()), 100 * s["boundary_false_positive_rate"].get<double>(),
                static_cast<long long>(s["boundary_beyond_grid"].get<std::int64_t>()), 100 * s["boundary_beyond_grid_rate"].get<double>());
  std::printf("%s/certify.json, certify.md, certify.png (%.1f s)\n", o.out.c_str(), seconds);
  return kOk;
}

}  // namespace

void add_nn_certify_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<CertifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "nn-certify", "Compare the NNDK network with grid kernels at kmax values it was not trained on, on its boundary h_nn = c too");
  cmd->add_option("model", o->model, "Network model file (advroad-nndk JSON)")->required();
  cmd->add_option("--out", o->out, "Output folder: certify.json, certify.md, certify.png")->required();
  cmd->add_option("--kmax-count", o->kmax_count, "Unseen kmax values, geometrically spread over the model's kmax range")->capture_default_str();
  cmd->add_option("--grid", o->grid, "Kernel grid ND,NMU,NV (default: the model's training grid)");
  cmd->add_option("--refine", o->refine, "Boundary lattice points per kernel grid step and axis")->capture_default_str();
  cmd->add_option("--bisection-steps", o->bisection_steps, "Halvings of a lattice edge to the level set")->capture_default_str();
  cmd->add_option("--margin", o->margin, "Planning a_max fraction (default: planning_accel_fraction of --config)");
  cmd->add_option("--config", o->config, "MPC configuration (YAML)")->capture_default_str();
  cmd->callback([o, &action] { action = [o] { return run_certify(*o); }; });
}

}  // namespace advroad::cli
