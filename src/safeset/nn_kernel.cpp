#include "safeset/nn_kernel.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "model/error.hpp"
#include "safeset/file_support.hpp"

namespace advroad {
namespace {

using file_support::read_all;
using file_support::vehicle_json;

using nlohmann::json;

const char* const kInputNames[4] = {"d", "mu", "v", "kmax"};

std::string number_text(double x, int digits) {
  char buf[64];
  if (digits >= 17) {
    const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest exact round trip
    return std::string(buf, r.ptr);
  }
  return fmt::format("{:.{}g}", x, digits);
}

// Line and column of a byte offset, for parse errors.
std::string position_of(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

// Typed access with errors naming the key path.
class Reader {
 public:
  Reader(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(path_ + ": " + (key.empty() ? "" : "'" + key + "' ") + what);
  }
  const json& at(const json& obj, const std::string& name, const std::string& key) const {
    if (!obj.is_object()) fail(key, "must be an object");
    const auto it = obj.find(name);
    if (it == obj.end()) fail(key.empty() ? name : key + "." + name, "is missing");
    return *it;
  }
  double number(const json& j, const std::string& key) const {
    if (!j.is_number()) fail(key, "must be a number, got " + j.dump());
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }
  int integer(const json& j, const std::string& key) const {
    if (!j.is_number_integer()) fail(key, "must be an integer, got " + j.dump());
    // get<int>() would wrap a larger value (version 4294967297 would read as 1).
    const bool fits = j.is_number_unsigned() ? j.get<std::uint64_t>() <= std::uint64_t{std::numeric_limits<int>::max()}
                                             : j.get<std::int64_t>() >= std::numeric_limits<int>::min() && j.get<std::int64_t>() <= std::numeric_limits<int>::max();
    if (!fits) fail(key, "is out of range, got " + j.dump());
    return j.get<int>();
  }
  std::string text(const json& j, const std::string& key) const {
    if (!j.is_string()) fail(key, "must be a string, got " + j.dump());
    return j.get<std::string>();
  }
  std::vector<double> numbers(const json& j, const std::string& key) const {
    if (!j.is_array()) fail(key, "must be an array of numbers");
    std::vector<double> out;
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(number(j[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }
  double field(const json& obj, const std::string& name, const std::string& key) const {
    return number(at(obj, name, key), key + "." + name);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

const char* activation_name(NnActivation a) {
  switch (a) {
    case NnActivation::elu: return "ELU";
    case NnActivation::relu: return "ReLU";
    case NnActivation::softplus: return "Softplus";
    case NnActivation::tanh: return "Tanh";
  }
  return "?";
}

NnActivation parse_activation(const std::string& name, const std::string& origin) {
  for (NnActivation a : {NnActivation::elu, NnActivation::relu, NnActivation::softplus, NnActivation::tanh})
    if (name == activation_name(a)) return a;
  throw InputError(origin + ": unknown activation '" + name + "' (valid: ELU, ReLU, Softplus, Tanh)");
}

bool activation_is_smooth(NnActivation a) { return a != NnActivation::relu; }

const char* speed_feature_name(SpeedFeature f) { return f == SpeedFeature::relative ? "relative" : "absolute"; }
const char* kmax_feature_name(KmaxFeature f) { return f == KmaxFeature::log ? "log" : "linear"; }

SpeedFeature parse_speed_feature(const std::string& name, const std::string& origin) {
  if (name == "absolute") return SpeedFeature::absolute;
  if (name == "relative") return SpeedFeature::relative;
  throw InputError(origin + ": unknown speed feature '" + name + "' (valid: absolute, relative)");
}

KmaxFeature parse_kmax_feature(const std::string& name, const std::string& origin) {
  if (name == "linear") return KmaxFeature::linear;
  if (name == "log") return KmaxFeature::log;
  throw InputError(origin + ": unknown kmax feature '" + name + "' (valid: linear, log)");
}

int NnModel::parameter_count() const {
  int n = 0;
  for (const NnLayer& l : layers) n += static_cast<int>(l.weights.size() + l.biases.size());
  return n;
}

void validate(const NnModel& m, const std::string& origin) {
  auto fail = [&](const std::string& what) { throw InputError(origin + ": " + what); };
  if (m.layers.size() < 2) fail("needs at least one hidden layer and the output layer, got " + std::to_string(m.layers.size()) + " layer(s)");
  Eigen::Index in = 4;
  for (std::size_t l = 0; l < m.layers.size(); ++l) {
    const NnLayer& layer = m.layers[l];
    const std::string name = "layers[" + std::to_string(l) + "]";
    if (layer.weights.rows() < 1) fail(name + ".weights has no rows");
    if (layer.weights.cols() != in)
      fail(name + ".weights has " + std::to_string(layer.weights.cols()) + " columns, expected " + std::to_string(in) +
           (l == 0 ? " (the inputs d, mu, v, kmax)" : " (the previous layer's width)"));
    if (layer.biases.size() != layer.weights.rows())
      fail(name + ".biases has " + std::to_string(layer.biases.size()) + " entries, expected " + std::to_string(layer.weights.rows()));
    if (!layer.weights.allFinite()) fail(name + ".weights has a non-finite value");
    if (!layer.biases.allFinite()) fail(name + ".biases has a non-finite value");
    in = layer.weights.rows();
  }
  if (m.layers.back().weights.rows() != 1)
    fail("the output layer has " + std::to_string(m.layers.back().weights.rows()) + " rows, expected 1");
  for (int i = 0; i < 4; ++i) {
    // max - min finite too: the half range divides, and an infinite one makes every input NaN.
    if (!std::isfinite(m.input_min[i]) || !std::isfinite(m.input_max[i]) || !(m.input_max[i] > m.input_min[i]) ||
        !std::isfinite(m.input_max[i] - m.input_min[i]))
      fail(std::string("input normalisation of ") + kInputNames[i] + " needs finite min < max");
  }
  if (!(m.cutoff > 0 && m.cutoff < 1)) fail("cutoff must be in (0, 1)");
  if (!(m.kmax_min > 0 && m.kmax_max > m.kmax_min) || !std::isfinite(m.kmax_max)) fail("kmax_range must satisfy 0 < min < max");
  if (!(m.d_min < 0 && m.d_max > 0) || !std::isfinite(m.d_min) || !std::isfinite(m.d_max))
    fail("d_range (the trained lane) must satisfy min < 0 < max");
  if (!(m.lane.left > 0 && m.lane.right > 0)) fail("lane half-widths must be positive");
  if (!(m.kernel_ts > 0)) fail("kernel ts must be positive");
}

NnModel read_nn_model(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": network file not found");
  const std::string text = read_all(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string hint;
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    const std::string rest = text.substr(std::min(at, text.size()), 10);
    const std::string before = at > 0 ? text.substr(at - 1, 1) : "";
    if (rest.rfind("NaN", 0) == 0 || rest.rfind("nan", 0) == 0 || rest.rfind("Inf", 0) == 0 || rest.rfind("inf", 0) == 0 ||
        ((before == "-") && (rest[0] == 'I' || rest[0] == 'i')))
      hint = ": a NaN or infinite value; every weight must be a finite number";
    throw InputError(path + ": not valid JSON at " + position_of(text, e.byte) + hint + " (" + e.what() + ")");
  } catch (const json::exception& e) {  // e.g. a number literal beyond the double range
    throw InputError(path + ": a value is out of range; every weight must be a finite number (" + e.what() + ")");
  }
  const Reader r(path);
  if (!j.is_object()) r.fail("", "must hold a JSON object");
  const std::string format = r.text(r.at(j, "format", ""), "format");
  if (format != NnModel::kFormat) r.fail("format", "is '" + format + "', expected '" + NnModel::kFormat + "' (not an advroad network file)");
  const int version = r.integer(r.at(j, "version", ""), "version");
  if (version != NnModel::kVersion)
    r.fail("version", "is " + std::to_string(version) + ", this build reads version " + std::to_string(NnModel::kVersion));

  NnModel m;
  m.activation = parse_activation(r.text(r.at(j, "activation", ""), "activation"), path);
  const std::string output = r.text(r.at(j, "output", ""), "output");
  if (output != "sigmoid") r.fail("output", "is '" + output + "', only 'sigmoid' is supported");

  const json& norm = r.at(j, "input_normalisation", "");
  const json& names = r.at(norm, "inputs", "input_normalisation");
  if (names != json::array({"d", "mu", "v", "kmax"})) r.fail("input_normalisation.inputs", "must be [\"d\", \"mu\", \"v\", \"kmax\"]");
  const json& features = r.at(norm, "features", "input_normalisation");
  m.features.speed = parse_speed_feature(r.text(r.at(features, "v", "input_normalisation.features"), "input_normalisation.features.v"),
                                         path + ": input_normalisation.features.v");
  m.features.kmax = parse_kmax_feature(r.text(r.at(features, "kmax", "input_normalisation.features"), "input_normalisation.features.kmax"),
                                       path + ": input_normalisation.features.kmax");
  const std::vector<double> lo = r.numbers(r.at(norm, "min", "input_normalisation"), "input_normalisation.min");
  const std::vector<double> hi = r.numbers(r.at(norm, "max", "input_normalisation"), "input_normalisation.max");
  if (lo.size() != 4 || hi.size() != 4) r.fail("input_normalisation", "min and max need 4 entries each (d, mu, v, kmax)");
  for (int i = 0; i < 4; ++i) {
    m.input_min[i] = lo[i];
    m.input_max[i] = hi[i];
    if (!(hi[i] > lo[i]))
      r.fail("input_normalisation", std::string("max must exceed min for ") + kInputNames[i]);
  }

  m.cutoff = r.number(r.at(j, "cutoff", ""), "cutoff");
  const std::vector<double> range = r.numbers(r.at(j, "kmax_range", ""), "kmax_range");
  if (range.size() != 2) r.fail("kmax_range", "must be [min, max]");
  m.kmax_min = range[0];
  m.kmax_max = range[1];
  const std::vector<double> lane_d = r.numbers(r.at(j, "d_range", ""), "d_range");
  if (lane_d.size() != 2) r.fail("d_range", "must be [min, max] (the trained lane's d range)");
  m.d_min = lane_d[0];
  m.d_max = lane_d[1];

  const json& kernels = r.at(j, "kernels", "");
  const json& lane = r.at(kernels, "lane_half_width", "kernels");
  m.lane.left = r.field(lane, "left", "kernels.lane_half_width");
  m.lane.right = r.field(lane, "right", "kernels.lane_half_width");
  m.game = r.text(r.at(kernels, "game", "kernels"), "kernels.game");
  m.kernel_ts = r.field(kernels, "ts", "kernels");
  const json& grid = r.at(kernels, "training_grid", "kernels");
  if (!grid.is_array() || grid.size() != 3) r.fail("kernels.training_grid", "must be [nd, nmu, nv]");
  for (int i = 0; i < 3; ++i) m.training_grid[i] = r.integer(grid[i], "kernels.training_grid[" + std::to_string(i) + "]");
  const json& car = r.at(kernels, "vehicle", "kernels");
  const std::string ck = "kernels.vehicle";
  m.car.wheelbase = r.field(car, "wheelbase", ck);
  m.car.rear_to_centre = r.field(car, "rear_to_centre", ck);
  m.car.length = r.field(car, "length", ck);
  m.car.width = r.field(car, "width", ck);
  m.car.a_comb_max = r.field(car, "a_comb_max", ck);
  m.car.delta_max = r.field(car, "delta_max", ck);
  m.car.accel_min = r.field(car, "accel_min", ck);
  m.car.accel_max = r.field(car, "accel_max", ck);
  m.car.mu_max = r.field(car, "mu_max", ck);
  m.car.v_cap = r.field(car, "v_cap", ck);

  if (j.contains("training")) m.training_json = nlohmann::ordered_json::parse(text).at("training").dump();  // keeps key order

  const json& layers = r.at(j, "layers", "");
  if (!layers.is_array()) r.fail("layers", "must be an array");
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string key = "layers[" + std::to_string(l) + "]";
    const json& w = r.at(layers[l], "weights", key);
    const std::vector<double> b = r.numbers(r.at(layers[l], "biases", key), key + ".biases");
    if (!w.is_array() || w.empty()) r.fail(key + ".weights", "must be a non-empty array of rows");
    NnLayer layer;
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < w.size(); ++i) {
      rows.push_back(r.numbers(w[i], key + ".weights[" + std::to_string(i) + "]"));
      if (rows.back().size() != rows.front().size())
        r.fail(key + ".weights", "rows have different lengths (" + std::to_string(rows.front().size()) + " and " +
                                     std::to_string(rows.back().size()) + ")");
    }
    layer.weights.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.front().size()));
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t k = 0; k < rows[i].size(); ++k) layer.weights(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rows[i][k];
    layer.biases = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
    if (const auto shape = layers[l].find("shape"); shape != layers[l].end()) {
      if (*shape != json::array({layer.weights.rows(), layer.weights.cols()}))
        r.fail(key + ".shape", "is " + shape->dump() + " but the weights are " + std::to_string(layer.weights.rows()) + " x " +
                                   std::to_string(layer.weights.cols()));
    }
    m.layers.push_back(std::move(layer));
  }
  validate(m, path);
  validate(m.car, path + ": kernels.vehicle");
  return m;
}

void write_nn_model(const NnModel& m, const std::string& path, int digits) {
  validate(m, path);
  nlohmann::ordered_json head;
  head["format"] = NnModel::kFormat;
  head["version"] = NnModel::kVersion;
  head["description"] =
      "advroad neural-network discriminating kernel: h_nn(d, mu, v, kmax) = sigmoid(output layer(activation(... "
      "activation(layers[0](normalised inputs))))); safe iff h_nn >= cutoff. See docs/nndk.md.";
  head["activation"] = activation_name(m.activation);
  head["output"] = "sigmoid";
  head["input_normalisation"] = {{"inputs", {"d", "mu", "v", "kmax"}},
                                 {"features", {{"v", speed_feature_name(m.features.speed)}, {"kmax", kmax_feature_name(m.features.kmax)}}},
                                 {"feature_definitions",
                                  "v: absolute = v [m/s], relative = v / min(sqrt(a_comb_max / kmax), v_cap) (vehicle below); "
                                  "kmax: linear = kmax [1/m], log = ln(kmax)"},
                                 {"rule", "x_n = (feature - (min + max) / 2) / ((max - min) / 2), min and max of the features"},
                                 {"min", m.input_min},
                                 {"max", m.input_max}};
  head["cutoff"] = m.cutoff;
  head["kmax_range"] = {m.kmax_min, m.kmax_max};
  head["d_range"] = {m.d_min, m.d_max};
  head["kernels"] = {{"lane_half_width", {{"left", m.lane.left}, {"right", m.lane.right}}},
                     {"game", m.game},
                     {"ts", m.kernel_ts},
                     {"training_grid", m.training_grid},
                     {"vehicle", nlohmann::ordered_json::parse(vehicle_json(m.car).dump())}};
  nlohmann::ordered_json training = nlohmann::ordered_json::object();
  try {
    training = nlohmann::ordered_json::parse(m.training_json.empty() ? "{}" : m.training_json);
  } catch (const json::exception&) {
    throw InputError(path + ": the model's training record is not valid JSON");
  }
  head["training"] = training;
  std::string text = head.dump(2);
  // Layers by hand: one matrix row per line keeps the file small and readable.
  std::ostringstream layers;
  layers << ",\n  \"layers\": [";
  for (std::size_t l = 0; l < m.layers.size(); ++l) {
    const NnLayer& layer = m.layers[l];
    layers << (l ? "," : "") << "\n    {\n      \"shape\": [" << layer.weights.rows() << ", " << layer.weights.cols()
           << "],\n      \"weights\": [";
    for (Eigen::Index i = 0; i < layer.weights.rows(); ++i) {
      layers << (i ? ",\n        [" : "\n        [");
      for (Eigen::Index k = 0; k < layer.weights.cols(); ++k) layers << (k ? ", " : "") << number_text(layer.weights(i, k), digits);
      layers << "]";
    }
    layers << "\n      ],\n      \"biases\": [";
    for (Eigen::Index i = 0; i < layer.biases.size(); ++i) layers << (i ? ", " : "") << number_text(layer.biases(i), digits);
    layers << "]\n    }";
  }
  layers << "\n  ]\n}\n";
  text.erase(text.find_last_of('}'));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  text += layers.str();

  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(path + ": folder " + parent.string() + " does not exist");
  const std::string tmp = path + ".partial-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path + ": cannot be written");
    out << text;
    if (!out) throw InputError(path + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

NnKernel::NnKernel(NnModel model, const std::string& origin) : model_(std::move(model)) {
  validate(model_, origin);
  for (int i = 0; i < 4; ++i) {
    const double half = (model_.input_max[i] - model_.input_min[i]) / 2.0;
    mid_[i] = model_.input_min[i] + half;
    inv_half_[i] = 1.0 / half;
  }
}

NnKernel NnKernel::load(const std::string& path) { return NnKernel(read_nn_model(path), path); }

void NnKernel::require_smooth(const std::string& origin) const {
  if (!activation_is_smooth(model_.activation))
    throw InputError(origin + ": activation " + activation_name(model_.activation) +
                     " is not differentiable at 0, so the network cannot be a constraint of the NLP "
                     "(which needs exact first and second derivatives); train it with ELU, Softplus or Tanh");
}

std::array<double, 4> NnKernel::normalised_inputs(const std::array<double, 4>& x) const {
  double vf = 0, kf = 0;
  nn_features(model_.features, model_.car, x[2], x[3], vf, kf);
  const std::array<double, 4> f{x[0], x[1], vf, kf};
  std::array<double, 4> n{};
  for (int i = 0; i < 4; ++i) n[i] = (f[i] - mid_[i]) * inv_half_[i];
  return n;
}

Eigen::VectorXd NnKernel::forward_batch(const Eigen::Matrix<double, 4, Eigen::Dynamic>& x) const {
  Eigen::MatrixXd h(4, x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const std::array<double, 4> n = normalised_inputs({x(0, c), x(1, c), x(2, c), x(3, c)});
    for (int i = 0; i < 4; ++i) h(i, c) = n[i];
  }
  for (std::size_t l = 0; l < model_.layers.size(); ++l) {
    const NnLayer& layer = model_.layers[l];
    Eigen::MatrixXd a = layer.weights * h;
    a.colwise() += layer.biases;
    if (l + 1 < model_.layers.size())
      a = a.unaryExpr([this](double v) { return nn_detail::activate(model_.activation, v); });
    h.swap(a);
  }
  return h.row(0).transpose().unaryExpr([](double v) { return nn_detail::sigmoid(v); });
}

double NnKernel::kink_distance(const std::array<double, 4>& x) const {
  const std::array<double, 4> n = normalised_inputs(x);
  Eigen::VectorXd h = Eigen::Map<const Eigen::Vector4d>(n.data());
  Eigen::MatrixXd jac = Eigen::MatrixXd::Identity(4, 4);  // d h / d (normalised inputs)
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l + 1 < model_.layers.size(); ++l) {
    const NnLayer& layer = model_.layers[l];
    const Eigen::VectorXd a = layer.weights * h + layer.biases;
    const Eigen::MatrixXd ja = layer.weights * jac;
    Eigen::VectorXd slope(a.size());
    for (Eigen::Index j = 0; j < a.size(); ++j) {
      const double g = ja.row(j).norm();
      if (g > 0) smallest = std::min(smallest, std::abs(a(j)) / g);
      // First derivative of the activation (continuous for ELU, Softplus, Tanh).
      switch (model_.activation) {
        case NnActivation::elu: slope(j) = a(j) > 0 ? 1.0 : std::exp(a(j)); break;
        case NnActivation::relu: slope(j) = a(j) > 0 ? 1.0 : 0.0; break;
        case NnActivation::softplus: slope(j) = nn_detail::sigmoid(a(j)); break;
        case NnActivation::tanh: slope(j) = 1.0 - std::tanh(a(j)) * std::tanh(a(j)); break;
      }
    }
    h = a.unaryExpr([this](double v) { return nn_detail::activate(model_.activation, v); });
    jac = slope.asDiagonal() * ja;
  }
  return smallest;
}

}  // namespace advroad
