// The ablation of SPEC section 6: nine networks on one data set, beside the paper's figures.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "learn/train.hpp"
#include "model/error.hpp"

namespace advroad::learn {
namespace {

namespace fs = std::filesystem;

std::string file_stem(const NetworkConfig& n) {
  std::string s = activation_name(n.activation);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return "nndk_" + s + "_" + std::to_string(n.depth) + "x" + std::to_string(n.width);
}

std::string pct(double fraction, int digits = 2) {
  return fmt::format("{:.{}f}", 100.0 * fraction, digits);
}

std::string pair(double a, double b) {
  return fmt::format("{:.2f}/{:.2f}", a, b);
}

// A variant finished by an earlier run: its figures from DIR/<stem>.metrics.json.
bool load_finished(const fs::path& model, const fs::path& metrics, const NetworkConfig& network, TrainResult& r) {
  if (!fs::exists(model) || !fs::exists(metrics)) return false;
  try {
    std::ifstream in(metrics);
    const nlohmann::json j = nlohmann::json::parse(in);
    auto set = [](const nlohmann::json& m) {
      SetMetrics s;
      s.points = m.at("points");
      s.safe_points = m.at("safe_points");
      s.accuracy = m.at("accuracy");
      s.false_negative = m.at("false_negative");
      s.false_positive = m.at("false_positive");
      s.bce = m.at("bce");
      return s;
    };
    r.validation = set(j.at("validation"));
    r.test = set(j.at("test"));
    r.train_seconds = j.at("training_seconds");
    r.eval_seconds = j.at("evaluation_seconds");
    r.model = read_nn_model(model.string());
    r.config.network = network;
  } catch (const std::exception& e) {
    throw InputError(metrics.string() + ": cannot resume from it (" + e.what() + "); delete it to train the variant again");
  }
  return true;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw InputError(path.string() + ": cannot be written");
  out << text;
}

}  // namespace

std::vector<AblationVariant> paper_ablation_variants() {
  using A = NnActivation;
  auto v = [](A a, int width, int depth, std::array<double, 2> acc, std::array<double, 2> fn, std::array<double, 2> fp) {
    AblationVariant x;
    x.network.activation = a;
    x.network.width = width;
    x.network.depth = depth;
    for (int i = 0; i < 2; ++i) x.paper_acc[i] = acc[i], x.paper_fn[i] = fn[i], x.paper_fp[i] = fp[i];
    return x;
  };
  return {
      v(A::elu, 16, 3, {99.33, 99.19}, {0.61, 0.70}, {0.05, 0.11}),
      v(A::relu, 16, 3, {98.82, 99.02}, {0.84, 0.88}, {0.34, 0.11}),
      v(A::softplus, 16, 3, {99.23, 99.15}, {0.71, 0.74}, {0.05, 0.11}),
      v(A::tanh, 16, 3, {99.30, 99.22}, {0.65, 0.66}, {0.04, 0.11}),
      v(A::elu, 8, 3, {98.96, 98.88}, {0.94, 0.96}, {0.09, 0.15}),
      v(A::elu, 32, 3, {99.42, 99.36}, {0.53, 0.53}, {0.05, 0.10}),
      v(A::elu, 128, 3, {99.52, 99.53}, {0.42, 0.39}, {0.05, 0.09}),
      v(A::elu, 16, 2, {98.89, 98.73}, {1.00, 1.14}, {0.11, 0.12}),
      v(A::elu, 16, 6, {99.41, 99.40}, {0.51, 0.52}, {0.08, 0.08}),
  };
}

std::string ablation_markdown(const std::vector<AblationRow>& rows, const NnConfig& base, const DatasetInfo& data) {
  std::ostringstream md;
  const TrainingConfig& t = base.training;
  md << "# NNDK ablation (SPEC section 6)\n\n"
     << "Every network trained with the same data set and schedule: " << t.epochs << " epochs, batch " << t.batch
     << ", Adam, lr " << t.learning_rate << " x " << t.lr_gamma << " every " << t.lr_step_epochs << " epochs, seed " << t.seed
     << ", " << t.threads << " threads, libtorch " << torch_version() << ", unsafe-point weight " << t.unsafe_weight
     << " in the cross-entropy, input features v " << speed_feature_name(base.network.features.speed) << " / kmax "
     << kmax_feature_name(base.network.features.kmax) << ". Cut-off c = " << base.cutoff << ". "
     << data.train_points << " training, " << data.validation_points << " validation, " << data.test_points
     << " test points (test = the two finer kernels at unseen kmax).\n\n"
     << "Figures are test/validation in percent of all points; fn = predicted unsafe where the kernel is safe, "
     << "fp = predicted safe where it is unsafe.\n\n"
     << "| network | params | acc % (ours) | acc % (paper) | fn % (ours) | fn % (paper) | fp % (ours) | fp % (paper) | train time [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const AblationRow& r : rows) {
    const TrainResult& x = r.result;
    const AblationVariant& v = r.variant;
    const std::string time = fmt::format("{:.1f}", x.train_seconds);
    md << "| " << variant_name(v.network) << " | " << x.model.parameter_count() << " | "
       << pct(x.test.accuracy) << "/" << pct(x.validation.accuracy) << " | " << pair(v.paper_acc[0], v.paper_acc[1]) << " | "
       << pct(x.test.false_negative) << "/" << pct(x.validation.false_negative) << " | " << pair(v.paper_fn[0], v.paper_fn[1])
       << " | " << pct(x.test.false_positive) << "/" << pct(x.validation.false_positive) << " | "
       << pair(v.paper_fp[0], v.paper_fp[1]) << " | " << time << " |\n";
  }
  return md.str();
}

std::string ablation_csv(const std::vector<AblationRow>& rows) {
  std::ostringstream csv;
  csv << "network,activation,depth,width,parameters,test_acc,test_fn,test_fp,val_acc,val_fn,val_fp,"
         "paper_test_acc,paper_test_fn,paper_test_fp,paper_val_acc,paper_val_fn,paper_val_fp,train_seconds,eval_seconds\n";
  for (const AblationRow& r : rows) {
    const TrainResult& x = r.result;
    const AblationVariant& v = r.variant;
    csv << fmt::format("{},{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f}\n",
                       variant_name(v.network), activation_name(v.network.activation), v.network.depth, v.network.width,
                       x.model.parameter_count(), 100 * x.test.accuracy, 100 * x.test.false_negative, 100 * x.test.false_positive,
                       100 * x.validation.accuracy, 100 * x.validation.false_negative, 100 * x.validation.false_positive,
                       v.paper_acc[0], v.paper_fn[0], v.paper_fp[0], v.paper_acc[1], v.paper_fn[1], v.paper_fp[1], x.train_seconds,
                       x.eval_seconds);
  }
  return csv.str();
}

std::vector<AblationRow> run_ablation(const Dataset& data, const NnConfig& base, const std::string& out_dir,
                                      const TrainProgress& progress,
                                      const std::function<void(const AblationVariant&, int, int)>& starting,
                                      const std::vector<std::string>& only) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) throw InputError(out_dir + ": cannot create the output folder");
  std::vector<AblationVariant> variants = paper_ablation_variants();
  for (const std::string& name : only)
    if (std::none_of(variants.begin(), variants.end(), [&](const AblationVariant& v) { return variant_name(v.network) == name; }))
      throw InputError("--only '" + name + "' is none of the ablation variants (names like 'ELU 3x16')");
  std::vector<AblationRow> rows;
  const DatasetInfo info = dataset_info(data);
  for (std::size_t i = 0; i < variants.size(); ++i) {
    NnConfig config = base;  // features, dropout and training as in base
    config.network.activation = variants[i].network.activation;
    config.network.width = variants[i].network.width;
    config.network.depth = variants[i].network.depth;
    variants[i].network = config.network;
    const fs::path model = fs::path(out_dir) / (file_stem(config.network) + ".json");
    const fs::path metrics = fs::path(out_dir) / (file_stem(config.network) + ".metrics.json");
    AblationRow row{variants[i], {}};
    // Variants already in the folder are kept (a long ablation can be resumed).
    if (!load_finished(model, metrics, config.network, row.result)) {
      if (!only.empty() && std::find(only.begin(), only.end(), variant_name(config.network)) == only.end()) continue;
      if (starting) starting(variants[i], static_cast<int>(i) + 1, static_cast<int>(variants.size()));
      row.result = train_nndk(data, config, progress);
      write_nn_model(row.result.model, model.string(), 9);
      write_text(metrics, metrics_json(row.result, model.filename().string()));
    }
    rows.push_back(std::move(row));
    write_text(fs::path(out_dir) / "ablation.md", ablation_markdown(rows, base, info));
    write_text(fs::path(out_dir) / "ablation.csv", ablation_csv(rows));
  }
  return rows;
}

}  // namespace advroad::learn
