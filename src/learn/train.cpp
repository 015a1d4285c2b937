#include "learn/train.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <torch/version.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "learn/torch_dataset.hpp"
#include "learn/torch_mlp.hpp"
#include "model/error.hpp"

namespace advroad::learn {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::ordered_json;
namespace fs = std::filesystem;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Sets the thread count for this run and restores the previous one afterwards.
class ThreadScope {
 public:
  explicit ThreadScope(int n) : previous_(at::get_num_threads()) { at::set_num_threads(n); }
  ~ThreadScope() { at::set_num_threads(previous_); }

 private:
  int previous_;
};

SetMetrics evaluate(Mlp& net, const torch::Tensor& x, const torch::Tensor& y, double cutoff) {
  torch::NoGradGuard no_grad;
  const std::int64_t n = x.size(0);
  const std::int64_t chunk = 1 << 16;
  const std::int64_t chunks = (n + chunk - 1) / chunk;
  struct Part {
    std::int64_t correct = 0, fn = 0, fp = 0, safe = 0;
    double bce = 0;
  };
  std::vector<Part> parts(static_cast<std::size_t>(chunks));
  // Chunks in parallel; each chunk's figures are independent of the split, and the
  // sums below run in chunk order, so the result does not depend on the thread count.
  at::parallel_for(0, chunks, 1, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t c = begin; c < end; ++c) {
      const std::int64_t len = std::min(chunk, n - c * chunk);
      const torch::Tensor xb = x.narrow(0, c * chunk, len), yb = y.narrow(0, c * chunk, len);
      const torch::Tensor logits = net->logits(xb).view(-1);
      const torch::Tensor predicted = torch::sigmoid(logits) >= cutoff;
      const torch::Tensor safe = yb > 0.5;
      Part& p = parts[static_cast<std::size_t>(c)];
      p.safe = safe.sum().item<std::int64_t>();
      p.correct = (predicted == safe).sum().item<std::int64_t>();
      p.fn = (safe & predicted.logical_not()).sum().item<std::int64_t>();
      p.fp = (predicted & safe.logical_not()).sum().item<std::int64_t>();
      p.bce = torch::binary_cross_entropy_with_logits(logits.to(torch::kDouble), yb.to(torch::kDouble), {}, {},
                                                       at::Reduction::Sum)
                  .item<double>();
    }
  });
  Part total;
  for (const Part& p : parts) {
    total.correct += p.correct, total.fn += p.fn, total.fp += p.fp, total.safe += p.safe;
    total.bce += p.bce;
  }
  SetMetrics m;
  m.points = n;
  m.safe_points = total.safe;
  if (n > 0) {
    m.accuracy = double(total.correct) / n;
    m.false_negative = double(total.fn) / n;
    m.false_positive = double(total.fp) / n;
    m.bce = total.bce / n;
  }
  return m;
}

SetMetrics combine(const std::vector<SetMetrics>& parts) {
  SetMetrics m;
  double correct = 0, fn = 0, fp = 0, bce = 0;
  for (const SetMetrics& p : parts) {
    m.points += p.points;
    m.safe_points += p.safe_points;
    correct += p.accuracy * p.points, fn += p.false_negative * p.points, fp += p.false_positive * p.points;
    bce += p.bce * p.points;
  }
  if (m.points > 0) {
    m.accuracy = correct / m.points, m.false_negative = fn / m.points, m.false_positive = fp / m.points;
    m.bce = bce / m.points;
  }
  return m;
}

ordered_json metrics_to_json(const SetMetrics& m) {
  return {{"points", m.points},          {"safe_points", m.safe_points},     {"accuracy", m.accuracy},
          {"false_negative", m.false_negative}, {"false_positive", m.false_positive}, {"bce", m.bce}};
}

ordered_json config_to_json(const NnConfig& c) {
  const TrainingConfig& t = c.training;
  return {{"network",
           {{"activation", activation_name(c.network.activation)},
            {"width", c.network.width},
            {"depth", c.network.depth},
            {"speed_feature", speed_feature_name(c.network.features.speed)},
            {"kmax_feature", kmax_feature_name(c.network.features.kmax)},
            {"dropout", c.network.dropout}}},
          {"training",
           {{"epochs", t.epochs},
            {"batch", t.batch},
            {"learning_rate", t.learning_rate},
            {"lr_step_epochs", t.lr_step_epochs},
            {"lr_gamma", t.lr_gamma},
            {"validation_fraction", t.validation_fraction},
            {"seed", t.seed},
            {"threads", t.threads},
            {"unsafe_weight", t.unsafe_weight}}},
          {"cutoff", c.cutoff},
          {"data",
           {{"half_width", c.data.half_width},
            {"game", game_name(c.data.game)},
            {"training_kmax", c.data.training_kmax},
            {"test_kmax", c.data.test_kmax},
            {"training_grid", c.data.training_grid},
            {"test_grid", c.data.test_grid}}}};
}

ordered_json summary_json(const TrainResult& r) {
  ordered_json per_kernel = ordered_json::array();
  for (const auto& [kmax, m] : r.test_per_kernel) {
    ordered_json j = metrics_to_json(m);
    j["kmax"] = kmax;
    per_kernel.push_back(j);
  }
  ordered_json test = metrics_to_json(r.test);
  test["per_kernel"] = per_kernel;
  return {{"variant", variant_name(r.config.network)},
          {"seed", r.config.training.seed},
          {"cutoff", r.config.cutoff},
          {"validation", metrics_to_json(r.validation)},
          {"test", test},
          {"training_seconds", r.train_seconds},
          {"evaluation_seconds", r.eval_seconds},
          {"data_seconds", r.data.seconds}};
}

}  // namespace

std::string torch_version() { return TORCH_VERSION; }

// --- data set --------------------------------------------------------------------

std::int64_t kernel_point_count(const Kernel& k, bool extra_layer) {
  return std::int64_t(k.spec.d.n) * k.spec.mu.n * (k.spec.v.n + (extra_layer ? 1 : 0));
}

void kernel_points(const Kernel& k, bool extra_layer, const NnFeatures& features, const std::array<double, 4>& min,
                   const std::array<double, 4>& max, float* x, float* y) {
  const KernelSpec& s = k.spec;
  std::array<double, 4> mid{}, inv_half{};
  for (int i = 0; i < 4; ++i) {
    const double half = (max[i] - min[i]) / 2.0;
    mid[i] = min[i] + half;
    inv_half[i] = 1.0 / half;
  }
  const int nv = s.v.n + (extra_layer ? 1 : 0);
  std::int64_t o = 0;
  for (int iv = 0; iv < nv; ++iv) {
    const bool extra = iv == s.v.n;
    const double v = extra ? s.v.value(s.v.n - 1) + s.v.step() : s.v.value(iv);
    double vf = 0, kf = 0;
    nn_features(features, s.car, v, s.kappa_max, vf, kf);
    const float vn = static_cast<float>((vf - mid[2]) * inv_half[2]);
    const float kn = static_cast<float>((kf - mid[3]) * inv_half[3]);
    for (int imu = 0; imu < s.mu.n; ++imu) {
      const float mun = static_cast<float>((s.mu.value(imu) - mid[1]) * inv_half[1]);
      for (int id = 0; id < s.d.n; ++id, ++o) {
        x[4 * o + 0] = static_cast<float>((s.d.value(id) - mid[0]) * inv_half[0]);
        x[4 * o + 1] = mun;
        x[4 * o + 2] = vn;
        x[4 * o + 3] = kn;
        y[o] = extra ? 0.0f : static_cast<float>(k.safe[static_cast<std::size_t>(s.index(id, imu, iv))]);
      }
    }
  }
}

std::shared_ptr<const Dataset> build_dataset(const KernelSet& kernels, const NnFeatures& features, double validation_fraction,
                                             std::uint64_t seed) {
  const auto t0 = Clock::now();
  if (kernels.training.size() < 2) throw InputError("NNDK data set: needs at least 2 training kernels");
  if (kernels.test.empty()) throw InputError("NNDK data set: needs at least 1 test kernel");
  if (!(validation_fraction > 0 && validation_fraction < 1)) throw InputError("NNDK data set: validation fraction must be in (0, 1)");
  auto data = std::make_shared<Dataset>();
  NnModel& meta = data->meta;
  // Normalisation: min and max of each feature over the training points (extra layer
  // included); the features grow with v, so the extremes are at the axis ends.
  std::array<double, 4> lo{INFINITY, INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  for (const Kernel& k : kernels.training) {
    const KernelSpec& s = k.spec;
    double v_lo = 0, v_hi = 0, kf = 0;
    nn_features(features, s.car, s.v.value(0), s.kappa_max, v_lo, kf);
    nn_features(features, s.car, s.v.value(s.v.n - 1) + s.v.step(), s.kappa_max, v_hi, kf);
    const double values[4][2] = {{s.d.value(0), s.d.value(s.d.n - 1)}, {s.mu.value(0), s.mu.value(s.mu.n - 1)}, {v_lo, v_hi}, {kf, kf}};
    for (int i = 0; i < 4; ++i) lo[i] = std::min(lo[i], values[i][0]), hi[i] = std::max(hi[i], values[i][1]);
  }
  double kmax_lo = INFINITY, kmax_hi = -INFINITY;
  for (const Kernel& k : kernels.training) kmax_lo = std::min(kmax_lo, k.spec.kappa_max), kmax_hi = std::max(kmax_hi, k.spec.kappa_max);
  meta.features = features;
  meta.input_min = lo;
  meta.input_max = hi;
  meta.kmax_min = kmax_lo;
  meta.kmax_max = kmax_hi;
  const KernelSpec& first = kernels.training.front().spec;
  meta.lane = first.lane;
  meta.d_min = first.d.value(0);
  meta.d_max = first.d.value(first.d.n - 1);
  meta.car = first.car;
  meta.game = game_name(first.game);
  meta.kernel_ts = first.ts;
  meta.training_grid = {first.d.n, first.mu.n, first.v.n};

  std::int64_t n = 0;
  for (const Kernel& k : kernels.training) n += kernel_point_count(k, true);
  torch::Tensor x = torch::empty({n, 4}, torch::kFloat), y = torch::empty({n}, torch::kFloat);
  std::int64_t offset = 0;
  for (const Kernel& k : kernels.training) {
    kernel_points(k, true, features, lo, hi, x.data_ptr<float>() + 4 * offset, y.data_ptr<float>() + offset);
    offset += kernel_point_count(k, true);
  }
  // The split has its own generator: the same seed gives the same split whatever the network.
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  const torch::Tensor perm = torch::randperm(n, gen, torch::kLong);
  const std::int64_t n_val = std::max<std::int64_t>(1, std::llround(double(n) * validation_fraction));
  const std::int64_t n_train = n - n_val;
  data->train_x = x.index_select(0, perm.narrow(0, 0, n_train));
  data->train_y = y.index_select(0, perm.narrow(0, 0, n_train));
  data->val_x = x.index_select(0, perm.narrow(0, n_train, n_val));
  data->val_y = y.index_select(0, perm.narrow(0, n_train, n_val));

  std::int64_t n_test = 0;
  for (const Kernel& k : kernels.test) {
    const std::int64_t m = kernel_point_count(k, false);
    torch::Tensor tx = torch::empty({m, 4}, torch::kFloat), ty = torch::empty({m}, torch::kFloat);
    kernel_points(k, false, features, lo, hi, tx.data_ptr<float>(), ty.data_ptr<float>());
    data->test_x.push_back(tx);
    data->test_y.push_back(ty);
    data->test_kmax.push_back(k.spec.kappa_max);
    n_test += m;
  }
  data->info.train_points = n_train;
  data->info.validation_points = n_val;
  data->info.test_points = n_test;
  data->info.input_min = lo;
  data->info.input_max = hi;
  data->info.seconds = seconds_since(t0);
  return data;
}

DatasetInfo dataset_info(const Dataset& data) { return data.info; }

// --- training ------------------------------------------------------------------

TrainResult train_nndk(const Dataset& data, const NnConfig& config, const TrainProgress& progress) {
  validate(config, "NNDK training config");
  if (config.network.features.speed != data.meta.features.speed || config.network.features.kmax != data.meta.features.kmax)
    throw InputError("NNDK training: the data set was built with other input features than network." +
                     std::string("speed_feature / kmax_feature"));
  const TrainingConfig& tc = config.training;
  const ThreadScope threads(tc.threads);
  torch::manual_seed(tc.seed);

  Mlp net(config.network.activation, config.network.width, config.network.depth, config.network.dropout);
  // Weighted cross-entropy through pos_weight = 1 / unsafe_weight: the same minimiser
  // as weighting the unsafe points (the loss is only scaled, which Adam ignores).
  const torch::Tensor pos_weight = torch::full({1}, 1.0 / tc.unsafe_weight, torch::kFloat);
  const bool weighted = tc.unsafe_weight != 1.0;
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(tc.learning_rate));

  TrainResult result;
  result.config = config;
  result.data = data.info;
  const std::int64_t n = data.train_x.size(0);
  const std::int64_t batch = tc.batch;
  const std::int64_t batches = (n + batch - 1) / batch;
  const auto t_start = Clock::now();
  for (int epoch = 0; epoch < tc.epochs; ++epoch) {
    const double lr = tc.learning_rate * std::pow(tc.lr_gamma, epoch / tc.lr_step_epochs);
    for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    net->train();
    // One shuffled contiguous copy per epoch; batches are slices of it.
    const torch::Tensor perm = torch::randperm(n, torch::kLong);
    const torch::Tensor xs = data.train_x.index_select(0, perm);
    const torch::Tensor ys = data.train_y.index_select(0, perm);
    double loss_sum = 0, running = 0;
    for (std::int64_t b = 0; b < batches; ++b) {
      const std::int64_t len = std::min(batch, n - b * batch);
      const torch::Tensor xb = xs.narrow(0, b * batch, len), yb = ys.narrow(0, b * batch, len);
      adam.zero_grad();
      const torch::Tensor logits = net->logits(xb).view(-1);
      const torch::Tensor loss = weighted ? torch::binary_cross_entropy_with_logits(logits, yb, {}, pos_weight)
                                          : torch::binary_cross_entropy_with_logits(logits, yb);
      loss.backward();
      adam.step();
      const double l = loss.item<double>();
      loss_sum += l;
      running = b == 0 ? l : 0.99 * running + 0.01 * l;
      if (progress.batch && (b % 500 == 0 || b + 1 == batches)) progress.batch(epoch + 1, b + 1, batches, running);
    }
    net->eval();
    EpochLog log;
    log.epoch = epoch + 1;
    log.learning_rate = lr;
    log.loss = loss_sum / double(batches);
    log.validation = evaluate(net, data.val_x, data.val_y, config.cutoff);
    log.seconds = seconds_since(t_start);
    result.epochs.push_back(log);
    if (progress.epoch) progress.epoch(log, tc.epochs);
  }
  result.train_seconds = seconds_since(t_start);

  const auto t_eval = Clock::now();
  result.validation = result.epochs.back().validation;
  std::vector<SetMetrics> parts;
  for (std::size_t i = 0; i < data.test_x.size(); ++i) {
    parts.push_back(evaluate(net, data.test_x[i], data.test_y[i], config.cutoff));
    result.test_per_kernel.emplace_back(data.test_kmax[i], parts.back());
  }
  result.test = combine(parts);
  result.eval_seconds = seconds_since(t_eval);

  NnModel& model = result.model;
  model = data.meta;
  model.activation = config.network.activation;
  model.layers = net->export_layers();
  model.cutoff = config.cutoff;
  ordered_json record = {{"trainer", "advroad train (libtorch " + torch_version() + ")"}, {"config", config_to_json(config)}};
  record["data"] = {{"train_points", data.info.train_points},
                    {"validation_points", data.info.validation_points},
                    {"test_points", data.info.test_points},
                    {"extra_v_layer", "one layer at top speed + grid step per training kernel, labelled unsafe"}};
  record["metrics"] = summary_json(result);
  model.training_json = record.dump();
  return result;
}

std::string metrics_json(const TrainResult& r, const std::string& model_file) {
  ordered_json j;
  j["model"] = model_file;
  j["variant"] = variant_name(r.config.network);
  j["parameters"] = r.model.parameter_count();
  j["cutoff"] = r.config.cutoff;
  j["metric_definitions"] =
      "accuracy = correct / points; false_negative = predicted unsafe where the kernel is safe, / points; "
      "false_positive = predicted safe where the kernel is unsafe, / points; predicted safe iff h_nn >= cutoff";
  j["validation"] = metrics_to_json(r.validation);
  ordered_json test = metrics_to_json(r.test);
  ordered_json per = ordered_json::array();
  for (const auto& [kmax, m] : r.test_per_kernel) {
    ordered_json e = metrics_to_json(m);
    e["kmax"] = kmax;
    per.push_back(e);
  }
  test["per_kernel"] = per;
  j["test"] = test;
  j["training_seconds"] = r.train_seconds;
  j["evaluation_seconds"] = r.eval_seconds;
  j["data_seconds"] = r.data.seconds;
  j["points"] = {{"train", r.data.train_points}, {"validation", r.data.validation_points}, {"test", r.data.test_points}};
  ordered_json epochs = ordered_json::array();
  for (const EpochLog& e : r.epochs)
    epochs.push_back({{"epoch", e.epoch},
                      {"learning_rate", e.learning_rate},
                      {"loss", e.loss},
                      {"validation_accuracy", e.validation.accuracy},
                      {"validation_false_negative", e.validation.false_negative},
                      {"validation_false_positive", e.validation.false_positive},
                      {"seconds", e.seconds}});
  j["epochs"] = epochs;
  j["config"] = config_to_json(r.config);
  j["environment"] = {{"libtorch", torch_version()}, {"threads", r.config.training.threads}};
  return j.dump(2) + "\n";
}

std::string write_training_outputs(const TrainResult& r, const std::string& model_path) {
  write_nn_model(r.model, model_path, 9);
  const fs::path metrics = fs::path(model_path).parent_path() / "metrics.json";
  std::ofstream out(metrics);
  if (!out) throw InputError(metrics.string() + ": cannot be written");
  out << metrics_json(r, fs::path(model_path).filename().string());
  if (!out) throw InputError(metrics.string() + ": write failed");
  return metrics.string();
}

}  // namespace advroad::learn
