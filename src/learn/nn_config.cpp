#include "learn/nn_config.hpp"

#include <cmath>

#include "model/config.hpp"
#include "model/data_dir.hpp"
#include "model/error.hpp"

namespace advroad::learn {
namespace {

std::string line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? " (line " + std::to_string(n.Mark().line + 1) + ")" : ""; }

std::vector<double> number_list(const YAML::Node& parent, const std::string& key, const std::string& origin) {
  const YAML::Node n = parent[key];
  if (!n.IsDefined() || n.IsNull()) return {};
  if (!n.IsSequence()) throw InputError(origin + ": key '" + key + "' must be a list of numbers, e.g. [0.1, 0.05]" + line_of(n));
  std::vector<double> out;
  for (const YAML::Node& item : n) {
    double v = 0;
    try {
      v = item.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(origin + ": key '" + key + "' must be a list of numbers, got '" + (item.IsScalar() ? item.Scalar() : "?") +
                       "'" + line_of(item));
    }
    if (!std::isfinite(v)) throw InputError(origin + ": key '" + key + "' has a non-finite entry" + line_of(item));
    out.push_back(v);
  }
  return out;
}

void grid_list(const YAML::Node& parent, const std::string& key, const std::string& origin, std::array<int, 3>& out) {
  const std::vector<double> v = number_list(parent, key, origin);
  if (v.empty() && !parent[key].IsDefined()) return;
  if (v.size() != 3) throw InputError(origin + ": key '" + key + "' must be [nd, nmu, nv]" + line_of(parent[key]));
  for (int i = 0; i < 3; ++i) {
    if (v[i] != std::floor(v[i]) || v[i] < 2 || v[i] > 100000)
      throw InputError(origin + ": key '" + key + "' needs integers >= 2" + line_of(parent[key]));
    out[i] = static_cast<int>(v[i]);
  }
}

}  // namespace

std::string default_nn_config_file() { return default_data_file("config/nn.yaml"); }

std::string variant_name(const NetworkConfig& n) {
  return std::string(activation_name(n.activation)) + " " + std::to_string(n.depth) + "x" + std::to_string(n.width);
}

void validate(const NnConfig& c, const std::string& origin) {
  auto fail = [&](const std::string& key, const std::string& rule) { throw InputError(origin + ": " + key + " " + rule); };
  if (c.network.width < 1 || c.network.width > 4096) fail("network.width", "must be in [1, 4096]");
  if (c.network.depth < 1 || c.network.depth > 64) fail("network.depth", "must be in [1, 64]");
  if (!(c.network.dropout >= 0 && c.network.dropout < 1)) fail("network.dropout", "must be in [0, 1)");
  const TrainingConfig& t = c.training;
  if (t.epochs < 1) fail("training.epochs", "must be >= 1");
  if (t.batch < 1) fail("training.batch", "must be >= 1");
  if (!(t.learning_rate > 0)) fail("training.learning_rate", "must be > 0");
  if (t.lr_step_epochs < 1) fail("training.lr_step_epochs", "must be >= 1");
  if (!(t.lr_gamma > 0 && t.lr_gamma <= 1)) fail("training.lr_gamma", "must be in (0, 1]");
  if (!(t.validation_fraction > 0 && t.validation_fraction < 1)) fail("training.validation_fraction", "must be in (0, 1)");
  if (t.threads < 1 || t.threads > 256) fail("training.threads", "must be in [1, 256]");
  if (!(t.unsafe_weight > 0 && t.unsafe_weight <= 1e6)) fail("training.unsafe_weight", "must be in (0, 1e6]");
  if (!(c.cutoff > 0 && c.cutoff < 1)) fail("cutoff", "must be in (0, 1)");
  const DataConfig& d = c.data;
  if (!(d.half_width > 0)) fail("data.half_width", "must be > 0");
  if (d.training_kmax.size() < 2) fail("data.training_kmax", "needs at least 2 curvatures");
  if (d.test_kmax.empty()) fail("data.test_kmax", "needs at least 1 curvature");
  for (const auto* list : {&d.training_kmax, &d.test_kmax})
    for (double k : *list)
      if (!(k > 0)) fail(list == &d.training_kmax ? "data.training_kmax" : "data.test_kmax", "entries must be > 0");
}

NnConfig load_nn_config(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  NnConfig c;
  FieldReader(root, path).section("network").section("training").number("cutoff", c.cutoff).section("data").reject_unknown();

  std::string activation = activation_name(c.network.activation);
  std::string speed_feature = speed_feature_name(c.network.features.speed);
  std::string kmax_feature = kmax_feature_name(c.network.features.kmax);
  FieldReader(root["network"], path + ": network")
      .text("activation", activation)
      .text("speed_feature", speed_feature)
      .text("kmax_feature", kmax_feature)
      .integer("width", c.network.width)
      .integer("depth", c.network.depth)
      .number("dropout", c.network.dropout)
      .reject_unknown();
  c.network.activation = parse_activation(activation, path + ": network.activation");
  c.network.features.speed = parse_speed_feature(speed_feature, path + ": network.speed_feature");
  c.network.features.kmax = parse_kmax_feature(kmax_feature, path + ": network.kmax_feature");

  int seed = static_cast<int>(c.training.seed);
  FieldReader(root["training"], path + ": training")
      .integer("epochs", c.training.epochs)
      .integer("batch", c.training.batch)
      .number("learning_rate", c.training.learning_rate)
      .integer("lr_step_epochs", c.training.lr_step_epochs)
      .number("lr_gamma", c.training.lr_gamma)
      .number("validation_fraction", c.training.validation_fraction)
      .integer("seed", seed)
      .integer("threads", c.training.threads)
      .number("unsafe_weight", c.training.unsafe_weight)
      .reject_unknown();
  if (seed < 0) throw InputError(path + ": training.seed must be >= 0");
  c.training.seed = static_cast<std::uint64_t>(seed);

  const YAML::Node data = root["data"];
  std::string game = game_name(c.data.game);
  FieldReader(data, path + ": data")
      .number("half_width", c.data.half_width)
      .text("game", game)
      .section("training_kmax")
      .section("test_kmax")
      .section("training_grid")
      .section("test_grid")
      .reject_unknown();
  try {
    c.data.game = parse_game(game);
  } catch (const InputError& e) {
    throw InputError(path + ": data.game: " + e.what());
  }
  if (data.IsDefined() && !data.IsNull()) {
    if (data["training_kmax"].IsDefined()) c.data.training_kmax = number_list(data, "training_kmax", path + ": data");
    if (data["test_kmax"].IsDefined()) c.data.test_kmax = number_list(data, "test_kmax", path + ": data");
    grid_list(data, "training_grid", path + ": data", c.data.training_grid);
    grid_list(data, "test_grid", path + ": data", c.data.test_grid);
  }
  validate(c, path);
  return c;
}

}  // namespace advroad::learn
