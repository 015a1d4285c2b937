// Label slow: re-trains the committed base network (models/nndk_elu_3x16.json) from
// the paper's kernel set (through the kernel cache) with the seed and configuration
// recorded in the file, and checks that the recorded metrics are reproduced.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "learn/train.hpp"

namespace advroad::learn {
namespace {

const std::string kModel = ADVROAD_SOURCE_DIR "/models/nndk_elu_3x16.json";

NnConfig config_from_record(const nlohmann::json& c) {
  NnConfig config;
  config.network.activation = parse_activation(c.at("network").at("activation"), kModel);
  config.network.width = c.at("network").at("width");
  config.network.depth = c.at("network").at("depth");
  config.network.dropout = c.at("network").value("dropout", 0.0);
  config.network.features.speed = parse_speed_feature(c.at("network").value("speed_feature", "absolute"), kModel);
  config.network.features.kmax = parse_kmax_feature(c.at("network").value("kmax_feature", "linear"), kModel);
  const auto& t = c.at("training");
  config.training.epochs = t.at("epochs");
  config.training.batch = t.at("batch");
  config.training.learning_rate = t.at("learning_rate");
  config.training.lr_step_epochs = t.at("lr_step_epochs");
  config.training.lr_gamma = t.at("lr_gamma");
  config.training.validation_fraction = t.at("validation_fraction");
  config.training.seed = t.at("seed");
  config.training.threads = t.at("threads");
  config.training.unsafe_weight = t.value("unsafe_weight", 1.0);
  config.cutoff = c.at("cutoff");
  const auto& d = c.at("data");
  config.data.half_width = d.at("half_width");
  config.data.game = parse_game(d.at("game"));
  config.data.training_kmax = d.at("training_kmax").get<std::vector<double>>();
  config.data.test_kmax = d.at("test_kmax").get<std::vector<double>>();
  config.data.training_grid = d.at("training_grid").get<std::array<int, 3>>();
  config.data.test_grid = d.at("test_grid").get<std::array<int, 3>>();
  return config;
}

void expect_close(const nlohmann::json& recorded, const SetMetrics& got, const char* set) {
  // 0.05 percentage points: far below the differences between networks in the
  // ablation, far above what reordering float sums on another machine changes.
  const double tol = 5e-4;
  EXPECT_EQ(recorded.at("points").get<std::int64_t>(), got.points) << set;
  EXPECT_NEAR(recorded.at("accuracy").get<double>(), got.accuracy, tol) << set;
  EXPECT_NEAR(recorded.at("false_negative").get<double>(), got.false_negative, tol) << set;
  EXPECT_NEAR(recorded.at("false_positive").get<double>(), got.false_positive, tol) << set;
}

TEST(Reproduce, CommittedBaseNetwork) {
  ASSERT_TRUE(std::filesystem::exists(kModel)) << kModel;
  const NnModel committed = read_nn_model(kModel);
  const auto record = nlohmann::json::parse(committed.training_json);
  const NnConfig config = config_from_record(record.at("config"));
  const KernelSet kernels = load_kernel_set(config.data, "", committed.car,
                                            [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); });
  const auto data = build_dataset(kernels, config.network.features, config.training.validation_fraction, config.training.seed);
  const TrainResult r = train_nndk(*data, config);
  std::fprintf(stderr, "re-trained in %.1f s: test acc %.4f %%, val acc %.4f %%\n", r.train_seconds, 100 * r.test.accuracy,
               100 * r.validation.accuracy);
  expect_close(record.at("metrics").at("validation"), r.validation, "validation");
  expect_close(record.at("metrics").at("test"), r.test, "test");
  // On the machine that trained it, the weights come out the same (float32 printed
  // with 9 digits); elsewhere only the metrics are compared.
  double worst = 0;
  for (std::size_t l = 0; l < committed.layers.size(); ++l)
    worst = std::max(worst, (committed.layers[l].weights - r.model.layers[l].weights).cwiseAbs().maxCoeff());
  std::fprintf(stderr, "largest weight difference to the committed model: %g\n", worst);
}

}  // namespace
}  // namespace advroad::learn
