// NNDK data set and a short training run on small kernels (21 x 17 x 27 training,
// 41 x 33 x 54 test grids): runs, writes the model and metrics.json, deterministic.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "learn/torch_dataset.hpp"
#include "learn/train.hpp"
#include "model/error.hpp"
#include "safeset/kernel_io.hpp"

namespace advroad::learn {
namespace {

namespace fs = std::filesystem;

NnConfig small_config() {
  NnConfig c;
  c.data.training_grid = {21, 17, 27};
  c.data.test_grid = {41, 33, 54};
  c.training.epochs = 2;
  c.training.lr_step_epochs = 1;
  return c;
}

// The small kernel set, computed once for the whole suite.
const KernelSet& small_kernels() {
  static const KernelSet set = [] {
    KernelSet s;
    const NnConfig c = small_config();
    const VehicleParams car;
    for (double k : c.data.training_kmax) {
      s.training.push_back(compute_kernel(paper_spec(car, {1.25, 1.25}, k, 21, 17, 27)));
    }
    for (double k : c.data.test_kmax) s.test.push_back(compute_kernel(paper_spec(car, {1.25, 1.25}, k, 41, 33, 54)));
    s.source = "computed in the test";
    return s;
  }();
  return set;
}

std::string temp_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("advroad_learn_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

TEST(NnConfig, BundledFileIsThePaperSetup) {
  const NnConfig file = load_nn_config(default_nn_config_file());
  const NnConfig d;
  EXPECT_EQ(file.network.activation, NnActivation::elu);
  EXPECT_EQ(file.network.width, 16);
  EXPECT_EQ(file.network.depth, 3);
  EXPECT_EQ(file.training.epochs, 9);
  EXPECT_EQ(file.training.batch, 1500);
  EXPECT_DOUBLE_EQ(file.training.learning_rate, 0.01);
  EXPECT_EQ(file.training.lr_step_epochs, 3);
  EXPECT_DOUBLE_EQ(file.training.lr_gamma, 0.1);
  EXPECT_DOUBLE_EQ(file.training.validation_fraction, 0.05);
  EXPECT_DOUBLE_EQ(file.cutoff, 0.25);
  EXPECT_EQ(file.network.features.speed, SpeedFeature::absolute);
  EXPECT_EQ(file.network.features.kmax, KmaxFeature::linear);
  EXPECT_EQ(file.network.dropout, 0.0);
  // The one deliberate difference to the paper (docs/nndk.md), and the committed seed.
  EXPECT_DOUBLE_EQ(file.training.unsafe_weight, 12.0);
  EXPECT_EQ(file.training.seed, 3u);
  EXPECT_EQ(file.data.training_kmax, d.data.training_kmax);
  EXPECT_EQ(file.data.test_kmax, d.data.test_kmax);
  EXPECT_EQ(file.data.training_grid, d.data.training_grid);
  EXPECT_EQ(file.data.test_grid, d.data.test_grid);
  EXPECT_EQ(file.data.half_width, 1.25);
}

TEST(NnConfig, BadFilesNameTheKey) {
  const std::string dir = temp_dir("config");
  auto error_of = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    try {
      load_nn_config(path);
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      return msg;
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("a.yaml", "network:\n  activation: GELU\n").find("unknown activation 'GELU'"), std::string::npos);
  EXPECT_NE(error_of("b.yaml", "network:\n  widht: 16\n").find("unknown key 'widht' (did you mean 'width'?)"), std::string::npos);
  EXPECT_NE(error_of("c.yaml", "training:\n  epochs: 0\n").find("training.epochs must be >= 1"), std::string::npos);
  EXPECT_NE(error_of("d.yaml", "data:\n  test_grid: [1, 2]\n").find("'test_grid' must be [nd, nmu, nv]"), std::string::npos);
  EXPECT_NE(error_of("e.yaml", "data:\n  training_kmax: 0.1\n").find("must be a list of numbers"), std::string::npos);
  EXPECT_NE(error_of("f.yaml", "cutoff: 1.5\n").find("cutoff must be in (0, 1)"), std::string::npos);
}

TEST(Dataset, PointsLabelsExtraLayerAndNormalisation) {
  const KernelSet& set = small_kernels();
  const auto data = build_dataset(set, NnFeatures{}, 0.05, 1);
  const DatasetInfo info = dataset_info(*data);
  const std::int64_t per_kernel = 21 * 17 * 28;
  EXPECT_EQ(info.train_points + info.validation_points, 13 * per_kernel);
  EXPECT_EQ(info.validation_points, std::llround(13 * per_kernel * 0.05));
  EXPECT_EQ(info.test_points, 2 * 41 * 33 * 54);
  // Normalisation from the training points: lane less half the car, heading range,
  // speed 0 to the largest top speed (35 m/s) plus one grid step, kmax range.
  EXPECT_NEAR(info.input_min[0], -0.3415, 1e-12);
  EXPECT_NEAR(info.input_max[0], 0.3415, 1e-12);
  EXPECT_NEAR(info.input_min[1], -0.2, 1e-12);
  EXPECT_NEAR(info.input_max[1], 0.2, 1e-12);
  EXPECT_EQ(info.input_min[2], 0.0);
  EXPECT_NEAR(info.input_max[2], 35.0 + 35.0 / 26, 1e-9);
  EXPECT_DOUBLE_EQ(info.input_min[3], 0.001);
  EXPECT_DOUBLE_EQ(info.input_max[3], 0.1);
  // Every input lies in [-1, 1]; labels are the kernels' safe cells (none in the extra layers).
  const torch::Tensor all_x = torch::cat({data->train_x, data->val_x}), all_y = torch::cat({data->train_y, data->val_y});
  EXPECT_LE(all_x.abs().max().item<float>(), 1.0f + 1e-6f);
  std::int64_t safe = 0;
  for (const Kernel& k : set.training) safe += k.stats.safe_cells;
  EXPECT_EQ(all_y.sum().item<double>(), double(safe));
  EXPECT_EQ(data->train_x.size(0), info.train_points);
  EXPECT_TRUE(data->train_x.is_contiguous());
  // Point layout of one kernel: d fastest, then mu, then v; the last layer unsafe.
  const Kernel& k = set.training[3];
  std::vector<float> x(4 * per_kernel), y(per_kernel);
  kernel_points(k, true, NnFeatures{}, info.input_min, info.input_max, x.data(), y.data());
  const KernelSpec& s = k.spec;
  const auto norm = [&](int i, double v) { return (v - (info.input_min[i] + info.input_max[i]) / 2) / ((info.input_max[i] - info.input_min[i]) / 2); };
  for (const auto& [id, imu, iv] : std::vector<std::array<int, 3>>{{0, 0, 0}, {20, 16, 26}, {7, 9, 13}, {3, 4, 27}}) {
    const std::int64_t o = id + 21 * (imu + 17 * iv);
    EXPECT_NEAR(x[4 * o + 0], norm(0, s.d.value(id)), 1e-6);
    EXPECT_NEAR(x[4 * o + 1], norm(1, s.mu.value(imu)), 1e-6);
    const double v = iv == 27 ? s.v.value(26) + s.v.step() : s.v.value(iv);
    EXPECT_NEAR(x[4 * o + 2], norm(2, v), 1e-6);
    EXPECT_NEAR(x[4 * o + 3], norm(3, s.kappa_max), 1e-6);
    EXPECT_EQ(y[o], iv == 27 ? 0.0f : float(k.safe[s.index(id, imu, iv)]));
  }
  // The split depends on the seed only.
  const auto again = build_dataset(set, NnFeatures{}, 0.05, 1);
  EXPECT_TRUE(torch::equal(again->val_x, data->val_x));
  const auto other = build_dataset(set, NnFeatures{}, 0.05, 2);
  EXPECT_FALSE(torch::equal(other->val_x, data->val_x));
}

TEST(Dataset, FeaturesAreThoseOfTheInference) {
  // With the relative speed and log kmax features, the training inputs are exactly the
  // normalised inputs NnKernel computes from (d, mu, v, kmax).
  const NnFeatures features{SpeedFeature::relative, KmaxFeature::log};
  const KernelSet& set = small_kernels();
  const auto data = build_dataset(set, features, 0.05, 1);
  const DatasetInfo info = dataset_info(*data);
  EXPECT_NEAR(info.input_max[2], 1.0 + 1.0 / 26, 1e-12);  // top speed plus one step, relative
  EXPECT_NEAR(info.input_min[3], std::log(0.001), 1e-12);
  EXPECT_NEAR(info.input_max[3], std::log(0.1), 1e-12);
  NnModel m = data->meta;
  m.layers = {NnLayer{Eigen::MatrixXd::Ones(2, 4), Eigen::VectorXd::Zero(2)}, NnLayer{Eigen::MatrixXd::Ones(1, 2), Eigen::VectorXd::Zero(1)}};
  const NnKernel net(m);
  for (const auto& [kp, extra] : std::vector<std::pair<const Kernel*, bool>>{{&set.training[0], true}, {&set.training[12], true}, {&set.test[1], false}}) {
    const Kernel& k = *kp;
    std::vector<float> x(4 * kernel_point_count(k, extra)), y(kernel_point_count(k, extra));
    kernel_points(k, extra, features, info.input_min, info.input_max, x.data(), y.data());
    const KernelSpec& s = k.spec;
    for (std::int64_t o = 0; o < s.cell_count(); o += 97) {
      const auto z = s.cell_state(o);
      const auto n = net.normalised_inputs({z.d, z.mu, z.v, s.kappa_max});
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[4 * o + i], n[i], 2e-7) << "input " << i;
    }
  }
}

TEST(Training, ShortRunWritesModelAndMetricsAndIsDeterministic) {
  const auto data = build_dataset(small_kernels(), NnFeatures{}, 0.05, 7);
  NnConfig config = small_config();
  config.training.seed = 7;
  int epochs_seen = 0;
  TrainProgress progress;
  progress.epoch = [&](const EpochLog& e, int total) {
    ++epochs_seen;
    EXPECT_EQ(total, 2);
    EXPECT_GT(e.validation.points, 0);
  };
  const TrainResult a = train_nndk(*data, config, progress);
  const TrainResult b = train_nndk(*data, config);
  EXPECT_EQ(epochs_seen, 2);
  ASSERT_EQ(a.epochs.size(), 2u);
  EXPECT_DOUBLE_EQ(a.epochs[0].learning_rate, 0.01);
  EXPECT_DOUBLE_EQ(a.epochs[1].learning_rate, 0.001);
  ASSERT_EQ(a.model.layers.size(), 4u);
  for (std::size_t l = 0; l < a.model.layers.size(); ++l) {
    EXPECT_EQ(a.model.layers[l].weights, b.model.layers[l].weights) << "layer " << l;
    EXPECT_EQ(a.model.layers[l].biases, b.model.layers[l].biases) << "layer " << l;
  }
  EXPECT_EQ(a.test.accuracy, b.test.accuracy);
  EXPECT_EQ(a.validation.false_positive, b.validation.false_positive);
  // Two epochs on small kernels already learn most of the set.
  EXPECT_GT(a.validation.accuracy, 0.8);
  EXPECT_GT(a.test.accuracy, 0.8);
  EXPECT_NEAR(a.test.accuracy + a.test.false_negative + a.test.false_positive, 1.0, 1e-12);
  ASSERT_EQ(a.test_per_kernel.size(), 2u);
  EXPECT_DOUBLE_EQ(a.test_per_kernel[0].first, 0.015);

  // Another seed trains another network.
  config.training.seed = 8;
  const TrainResult c = train_nndk(*data, config);
  EXPECT_NE(c.model.layers[0].weights, a.model.layers[0].weights);

  // Files: the model loads back and gives the trained network's figures.
  const std::string dir = temp_dir("short");
  const std::string model_path = dir + "/model.json";
  const std::string metrics_path = write_training_outputs(a, model_path);
  EXPECT_EQ(fs::path(metrics_path), fs::path(dir) / "metrics.json");
  const NnKernel net = NnKernel::load(model_path);
  EXPECT_EQ(net.model().parameter_count(), 4 * 16 + 16 + 2 * (16 * 16 + 16) + 16 + 1);
  EXPECT_DOUBLE_EQ(net.kmax_min(), 0.001);
  EXPECT_DOUBLE_EQ(net.kmax_max(), 0.1);
  EXPECT_DOUBLE_EQ(net.model().lane.left, 1.25);
  EXPECT_EQ(net.model().training_grid, (std::array<int, 3>{21, 17, 27}));
  const auto record = nlohmann::json::parse(net.model().training_json);
  EXPECT_EQ(record.at("config").at("training").at("seed"), 7);
  EXPECT_DOUBLE_EQ(record.at("metrics").at("test").at("accuracy").get<double>(), a.test.accuracy);
  std::ifstream in(metrics_path);
  const auto metrics = nlohmann::json::parse(in);
  EXPECT_EQ(metrics.at("model"), "model.json");
  EXPECT_DOUBLE_EQ(metrics.at("test").at("accuracy").get<double>(), a.test.accuracy);
  EXPECT_DOUBLE_EQ(metrics.at("validation").at("false_positive").get<double>(), a.validation.false_positive);
  EXPECT_EQ(metrics.at("epochs").size(), 2u);
  EXPECT_GT(metrics.at("training_seconds").get<double>(), 0.0);
  // Re-measuring the written model (Eigen, double, 9-digit weights) on the test
  // kernels gives the trained figures up to points within float rounding of the cut-off.
  std::int64_t correct = 0, total = 0;
  for (const Kernel& k : small_kernels().test) {
    const KernelSpec& s = k.spec;
    for (std::int64_t cell = 0; cell < s.cell_count(); ++cell) {
      const auto z = s.cell_state(cell);
      correct += net.is_safe(z.d, z.mu, z.v, s.kappa_max) == bool(k.safe[static_cast<std::size_t>(cell)]);
      ++total;
    }
  }
  EXPECT_NEAR(double(correct) / total, a.test.accuracy, 2.0 / total);
}

TEST(KernelSet, ReadsAFolderAndChecksItAgainstTheConfig) {
  const std::string dir = temp_dir("kernels");
  const KernelSet& set = small_kernels();
  NnConfig c = small_config();
  c.data.training_kmax = {0.1, 0.05};
  c.data.test_kmax = {0.015};
  write_kernel(set.training[0], dir + "/" + training_kernel_name(0.1));
  write_kernel(set.training[1], dir + "/" + training_kernel_name(0.05));
  write_kernel(set.test[0], dir + "/" + test_kernel_name(0.015));
  EXPECT_EQ(training_kernel_name(0.0015), "Disc-666.bin");
  EXPECT_EQ(test_kernel_name(0.0035), "Disc-Test-285.bin");
  std::vector<std::string> lines;
  const KernelSet read = load_kernel_set(c.data, dir, VehicleParams{}, [&](const std::string& l) { lines.push_back(l); });
  ASSERT_EQ(read.training.size(), 2u);
  ASSERT_EQ(read.test.size(), 1u);
  EXPECT_EQ(read.training[1].safe, set.training[1].safe);
  EXPECT_EQ(lines.size(), 3u);
  // A grid that does not match the config names the file and the parameter.
  c.data.test_grid = {201, 161, 270};
  try {
    load_kernel_set(c.data, dir, VehicleParams{}, {});
    ADD_FAILURE() << "grid mismatch accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("Disc-Test-66"), std::string::npos) << msg;
    EXPECT_NE(msg.find("grid.d.n"), std::string::npos) << msg;
  }
  // A missing file.
  c.data.test_grid = {41, 33, 54};
  c.data.test_kmax = {0.0035};
  try {
    load_kernel_set(c.data, dir, VehicleParams{}, {});
    ADD_FAILURE() << "missing kernel accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Disc-Test-285.bin: kernel file not found"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace advroad::learn
