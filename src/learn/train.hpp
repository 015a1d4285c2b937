#pragma once
// NNDK training with libtorch (SPEC section 6). This header is libtorch-free: the
// data set is opaque, results are plain structs, the network comes out as NnModel.
//
// Data set: every cell (d, mu, v) of every training kernel with its kmax, labelled 1
// inside the kernel, plus one v layer just above each kernel's top speed labelled 0;
// inputs (the features of NnFeatures) normalised to [-1, 1] by the training set's
// min/max; a random split
// (validation_fraction, fixed seed) into training and validation points. The test
// set is the test kernels (unseen kmax, finer grid), without an extra layer.
//
// Training: Adam on binary cross-entropy of the sigmoid output (computed from the
// logit, torch's binary_cross_entropy_with_logits: the same loss, numerically stable),
// StepLR schedule, the training points shuffled every epoch (torch::randperm), one
// contiguous copy per epoch sliced into batches.
//
// Determinism: torch::manual_seed(seed) seeds the weight initialisation and the
// shuffles, the split has its own generator seeded with seed; no op used is
// non-deterministic on the CPU, reductions split work by a fixed rule, and the dense
// layers' products run single-threaded in Eigen, so a run is bit-for-bit reproducible
// for a given seed, thread count, build and machine.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "learn/kernel_set.hpp"
#include "learn/nn_config.hpp"
#include "safeset/nn_kernel.hpp"

namespace advroad::learn {

// Classification figures at the cut-off, as fractions of all points (SPEC section 6).
struct SetMetrics {
  std::int64_t points = 0;
  std::int64_t safe_points = 0;   // label 1
  double accuracy = 0.0;          // correct / points
  double false_negative = 0.0;    // predicted unsafe, kernel safe, / points
  double false_positive = 0.0;    // predicted safe, kernel unsafe, / points
  double bce = 0.0;               // mean binary cross-entropy
};

struct EpochLog {
  int epoch = 0;  // 1-based
  double learning_rate = 0.0;
  double loss = 0.0;  // mean training loss over the epoch's batches
  SetMetrics validation;
  double seconds = 0.0;  // since training started
};

class Dataset;  // libtorch tensors; defined in torch_dataset.hpp

struct DatasetInfo {
  std::int64_t train_points = 0, validation_points = 0, test_points = 0;
  std::array<double, 4> input_min{}, input_max{};
  double seconds = 0.0;
};

std::shared_ptr<const Dataset> build_dataset(const KernelSet& kernels, const NnFeatures& features, double validation_fraction,
                                             std::uint64_t seed);
DatasetInfo dataset_info(const Dataset& data);

struct TrainResult {
  NnModel model;
  NnConfig config;
  DatasetInfo data;
  SetMetrics validation, test;
  std::vector<std::pair<double, SetMetrics>> test_per_kernel;  // (kmax, metrics)
  std::vector<EpochLog> epochs;
  double train_seconds = 0.0;  // the epochs (optimisation and per-epoch validation)
  double eval_seconds = 0.0;   // final validation and test evaluation
};

struct TrainProgress {
  // After every epoch.
  std::function<void(const EpochLog&, int epochs)> epoch;
  // Every few hundred batches (live progress on a terminal).
  std::function<void(int epoch, std::int64_t batch, std::int64_t batches, double running_loss)> batch;
};

// Trains config.network with config.training on the data set and measures it. The
// data set must have been built with config.network.features (checked), and its
// split comes from the validation fraction and seed it was built with.
TrainResult train_nndk(const Dataset& data, const NnConfig& config, const TrainProgress& progress = {});

// metrics.json: the figures above, times, data sizes, config and environment.
std::string metrics_json(const TrainResult& r, const std::string& model_file);
// Writes the model file (weights at float32 precision) and metrics.json beside it.
// Returns the metrics path.
std::string write_training_outputs(const TrainResult& r, const std::string& model_path);

// --- ablation (SPEC section 6) -------------------------------------------------

struct AblationVariant {
  NetworkConfig network;
  // The paper's (test, validation) figures in percent.
  double paper_acc[2] = {}, paper_fn[2] = {}, paper_fp[2] = {};
};
// ELU/ReLU/Softplus/Tanh 3x16, ELU 3x8, 3x32, 3x128, 2x16, 6x16.
std::vector<AblationVariant> paper_ablation_variants();

struct AblationRow {
  AblationVariant variant;
  TrainResult result;
};

// Trains every variant (the rest of `base` unchanged) on one data set, writing
// DIR/<variant>.json and .metrics.json as each finishes, and DIR/ablation.md and .csv
// after each (so a long run can be watched). A variant whose two files are already in
// DIR is not trained again (resume; delete them to retrain). `only` restricts the
// training to the named variants ("ELU 3x16"), empty = all.
std::vector<AblationRow> run_ablation(const Dataset& data, const NnConfig& base, const std::string& out_dir,
                                      const TrainProgress& progress = {},
                                      const std::function<void(const AblationVariant&, int index, int count)>& starting = {},
                                      const std::vector<std::string>& only = {});

std::string ablation_markdown(const std::vector<AblationRow>& rows, const NnConfig& base, const DatasetInfo& data);
std::string ablation_csv(const std::vector<AblationRow>& rows);

// libtorch version and the thread count in use, for the records.
std::string torch_version();

}  // namespace advroad::learn
