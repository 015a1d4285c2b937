// advroad train: learn the neural-network discriminating kernel (SPEC section 6) from
// the paper's kernel set with libtorch, or run the ablation of nine networks.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_common.hpp"
#include "learn/train.hpp"
#include "model/error.hpp"
#include "model/vehicle.hpp"

namespace advroad::cli {
namespace {

namespace fs = std::filesystem;

struct TrainOptions {
  std::string kernels_dir;
  std::string config_file = learn::default_nn_config_file();
  std::string vehicle_file = default_vehicle_file();
  long long seed = -1;
  int threads = 0;
  int epochs = 0;
  std::string out;
  bool ablation = false;
  std::string out_dir;
  std::vector<std::string> only;
};

std::string percent(double x) {
  return fmt::format("{:.3f} %", 100 * x);
}

learn::TrainProgress progress_lines() {
  learn::TrainProgress p;
  const bool live = stderr_is_terminal();
  if (live) {
    p.batch = [](int epoch, std::int64_t b, std::int64_t n, double loss) {
      std::fprintf(stderr, "\r  epoch %d: batch %lld/%lld, loss %.4f   ", epoch, static_cast<long long>(b), static_cast<long long>(n), loss);
      std::fflush(stderr);
    };
  }
  p.epoch = [live](const learn::EpochLog& e, int epochs) {
    if (live) std::fprintf(stderr, "\r%70s\r", "");
    std::fprintf(stderr, "epoch %d/%d  lr %-7g loss %.5f  val acc %s (fn %s, fp %s)  %.1f s\n", e.epoch, epochs, e.learning_rate,
                 e.loss, percent(e.validation.accuracy).c_str(), percent(e.validation.false_negative).c_str(),
                 percent(e.validation.false_positive).c_str(), e.seconds);
    std::fflush(stderr);
  };
  return p;
}

void print_metrics(const learn::TrainResult& r) {
  auto row = [](const char* name, const learn::SetMetrics& m) {
    std::printf("%-12s acc %s  fn %s  fp %s  (%lld points)\n", name, percent(m.accuracy).c_str(), percent(m.false_negative).c_str(),
                percent(m.false_positive).c_str(), static_cast<long long>(m.points));
  };
  std::printf("%s, cut-off %g, seed %llu\n", learn::variant_name(r.config.network).c_str(), r.config.cutoff,
              static_cast<unsigned long long>(r.config.training.seed));
  row("test", r.test);
  for (const auto& [kmax, m] : r.test_per_kernel) {
    row(fmt::format("  kmax {:g}", kmax).c_str(), m);
  }
  row("validation", r.validation);
  std::printf("training     %.1f s (%d epochs), evaluation %.1f s, data set %.1f s\n", r.train_seconds,
              static_cast<int>(r.epochs.size()), r.eval_seconds, r.data.seconds);
}

int run(const TrainOptions& o) {
  // Every input checked before minutes of work.
  if (o.ablation ? o.out_dir.empty() : o.out.empty())
    throw InputError(o.ablation ? "advroad train --ablation needs --out-dir DIR" : "advroad train needs --out MODEL.json (or --ablation --out-dir DIR)");
  learn::NnConfig config = learn::load_nn_config(o.config_file);
  if (o.seed >= 0) config.training.seed = static_cast<std::uint64_t>(o.seed);
  if (o.threads > 0) config.training.threads = o.threads;
  if (o.epochs > 0) config.training.epochs = o.epochs;
  learn::validate(config, o.config_file);
  if (!o.ablation) {
    if (fs::path(o.out).extension() != ".json") throw InputError(o.out + ": the model file must end in .json");
    const fs::path parent = fs::absolute(o.out).parent_path();
    if (!fs::is_directory(parent)) throw InputError(o.out + ": folder " + parent.string() + " does not exist");
  }
  const VehicleParams car = o.kernels_dir.empty() ? load_vehicle(o.vehicle_file) : VehicleParams{};

  const auto t0 = std::chrono::steady_clock::now();
  std::fprintf(stderr, "kernels: %s\n", o.kernels_dir.empty() ? "from the kernel cache (computed when missing)" : o.kernels_dir.c_str());
  const learn::KernelSet kernels = learn::load_kernel_set(config.data, o.kernels_dir, car, [](const std::string& line) {
    std::fprintf(stderr, "  %s\n", line.c_str());
    std::fflush(stderr);
  });
  const auto data = learn::build_dataset(kernels, config.network.features, config.training.validation_fraction, config.training.seed);
  const learn::DatasetInfo info = learn::dataset_info(*data);
  std::fprintf(stderr, "data set: %lld training, %lld validation, %lld test points (%.1f s); %d threads, libtorch %s\n",
               static_cast<long long>(info.train_points), static_cast<long long>(info.validation_points),
               static_cast<long long>(info.test_points), info.seconds, config.training.threads, learn::torch_version().c_str());

  if (o.ablation) {
    const auto rows = learn::run_ablation(*data, config, o.out_dir, progress_lines(),
                                          [](const learn::AblationVariant& v, int i, int n) {
                                            std::fprintf(stderr, "[%d/%d] %s\n", i, n, learn::variant_name(v.network).c_str());
                                          },
                                          o.only);
    for (const auto& r : rows) print_metrics(r.result);
    std::printf("ablation of %zu networks in %s (ablation.md, ablation.csv), %.1f s in all\n", rows.size(), o.out_dir.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return kOk;
  }
  std::fprintf(stderr, "training %s\n", learn::variant_name(config.network).c_str());
  const learn::TrainResult result = learn::train_nndk(*data, config, progress_lines());
  const std::string metrics = learn::write_training_outputs(result, o.out);
  print_metrics(result);
  std::printf("model -> %s, metrics -> %s (%.1f s in all)\n", o.out.c_str(), metrics.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return kOk;
}

}  // namespace

void configure_train_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = &app;
  cmd->add_option("--kernels", o->kernels_dir,
                  "Folder of kernels from `advroad kernel --paper-set` (default: the kernel cache, computing what is missing)");
  cmd->add_option("--config", o->config_file, "Network, training and data configuration (YAML)")->capture_default_str();
  cmd->add_option("--vehicle", o->vehicle_file, "Vehicle parameters for kernels computed through the cache")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Override training.seed");
  cmd->add_option("--threads", o->threads, "Override training.threads");
  cmd->add_option("--epochs", o->epochs, "Override training.epochs");
  cmd->add_option("--out", o->out, "Model file to write (JSON); metrics.json goes beside it");
  cmd->add_flag("--ablation", o->ablation, "Train the nine networks of the paper's ablation instead");
  cmd->add_option("--out-dir", o->out_dir, "Output folder for --ablation (models, ablation.md, ablation.csv)");
  cmd->add_option("--only", o->only, "With --ablation: train only these variants (e.g. --only 'ELU 3x16')");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace advroad::cli
