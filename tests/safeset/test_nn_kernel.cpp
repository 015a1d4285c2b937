// NNDK inference (safeset/nn_kernel): file round trip, batch and scalar paths,
// exact AutoDiff derivatives against central finite differences, and bad files.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <unistd.h>
#include <unsupported/Eigen/AutoDiff>

#include "model/error.hpp"
#include "safeset/nn_kernel.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;

using Ad1 = Eigen::AutoDiffScalar<Eigen::Vector3d>;
using Ad2 = Eigen::AutoDiffScalar<Eigen::Matrix<Ad1, 3, 1>>;
using Ad1k = Eigen::AutoDiffScalar<Eigen::Vector4d>;

NnModel random_model(NnActivation act, int width, int depth, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  NnModel m;
  m.activation = act;
  int in = 4;
  for (int l = 0; l <= depth; ++l) {
    const int out = l == depth ? 1 : width;
    NnLayer layer;
    layer.weights = Eigen::MatrixXd::NullaryExpr(out, in, [&] { return u(rng) * 1.5; });
    layer.biases = Eigen::VectorXd::NullaryExpr(out, [&] { return u(rng) * 0.5; });
    m.layers.push_back(layer);
    in = out;
  }
  m.input_min = {-0.3415, -0.2, 0.0, 0.001};
  m.input_max = {0.3415, 0.2, 35.26, 0.1};
  m.kmax_min = 0.001;
  m.kmax_max = 0.1;
  m.d_min = -0.3415;
  m.d_max = 0.3415;
  m.training_grid = {101, 81, 135};
  return m;
}

fs::path temp_dir() { return fs::temp_directory_path() / ("advroad_nn_" + std::to_string(::getpid())); }

std::string temp_file(const std::string& name) {
  fs::create_directories(temp_dir());
  return (temp_dir() / name).string();
}

// Removes this run's temporary files at the end.
struct TempFiles : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(temp_dir(), ec);
  }
};
[[maybe_unused]] const ::testing::Environment* const kTempFiles = ::testing::AddGlobalTestEnvironment(new TempFiles);

std::array<double, 4> random_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-0.34, 0.34), mu(-0.2, 0.2), v(0.0, 35.0), lk(std::log(0.001), std::log(0.1));
  return {d(rng), mu(rng), v(rng), std::exp(lk(rng))};
}

double value(const NnKernel& k, std::array<double, 3> z, double kmax) { return k.forward(z, kmax); }

Eigen::Vector3d ad_gradient(const NnKernel& k, const std::array<double, 3>& z, double kmax, double* out_value = nullptr) {
  std::array<Ad1, 3> x;
  for (int i = 0; i < 3; ++i) x[i] = Ad1(z[i], 3, i);
  const Ad1 y = k.forward(x, kmax);
  if (out_value) *out_value = y.value();
  return y.derivatives();
}

Eigen::Matrix3d ad_hessian(const NnKernel& k, const std::array<double, 3>& z, double kmax, Eigen::Vector3d* grad = nullptr) {
  std::array<Ad2, 3> x;
  for (int i = 0; i < 3; ++i) {
    x[i].value() = Ad1(z[i], 3, i);
    for (int j = 0; j < 3; ++j) x[i].derivatives()(j) = Ad1(i == j ? 1.0 : 0.0, Eigen::Vector3d::Zero());
  }
  const Ad2 y = k.forward(x, kmax);
  Eigen::Matrix3d h;
  for (int i = 0; i < 3; ++i) {
    if (grad) (*grad)(i) = y.derivatives()(i).value();
    for (int j = 0; j < 3; ++j) h(i, j) = y.derivatives()(i).derivatives()(j);
  }
  return h;
}

TEST(NnKernel, FileRoundTripIsExact) {
  const NnModel m = random_model(NnActivation::elu, 16, 3, 1);
  const std::string path = temp_file("roundtrip.json");
  write_nn_model(m, path);
  const NnModel back = read_nn_model(path);
  ASSERT_EQ(back.layers.size(), m.layers.size());
  for (std::size_t l = 0; l < m.layers.size(); ++l) {
    EXPECT_EQ(back.layers[l].weights, m.layers[l].weights);
    EXPECT_EQ(back.layers[l].biases, m.layers[l].biases);
  }
  EXPECT_EQ(back.input_min, m.input_min);
  EXPECT_EQ(back.input_max, m.input_max);
  EXPECT_EQ(back.activation, m.activation);
  EXPECT_EQ(back.kmax_min, m.kmax_min);
  EXPECT_EQ(back.kmax_max, m.kmax_max);
  EXPECT_EQ(back.training_grid, m.training_grid);
  EXPECT_EQ(back.lane.left, 1.25);
  EXPECT_EQ(back.car.wheelbase, m.car.wheelbase);
  // Float-precision writing (what the trainer does) stays within float rounding.
  write_nn_model(m, path, 9);
  const NnModel back9 = read_nn_model(path);
  EXPECT_LT((back9.layers[1].weights - m.layers[1].weights).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(NnKernel, ScalarBatchAndFourInputPathsAgree) {
  for (NnActivation act : {NnActivation::elu, NnActivation::softplus, NnActivation::tanh, NnActivation::relu}) {
    const NnKernel k(random_model(act, 16, 3, 2));
    std::mt19937 rng(3);
    Eigen::Matrix<double, 4, Eigen::Dynamic> x(4, 200);
    for (int c = 0; c < x.cols(); ++c) {
      const auto p = random_point(rng);
      for (int i = 0; i < 4; ++i) x(i, c) = p[i];
    }
    const Eigen::VectorXd batch = k.forward_batch(x);
    for (int c = 0; c < x.cols(); ++c) {
      const double s = k.forward(x(0, c), x(1, c), x(2, c), x(3, c));
      EXPECT_NEAR(s, batch(c), 1e-12) << activation_name(act);
      EXPECT_NEAR(s, k.forward(std::array<double, 4>{x(0, c), x(1, c), x(2, c), x(3, c)}), 1e-15);
      EXPECT_GT(s, 0.0);
      EXPECT_LT(s, 1.0);
    }
  }
}

// Gradient against central differences of the value, Hessian against central
// differences of the exact gradient. For ELU, points within 1e-3 (normalised units, 100
// difference steps) of a neuron's kink are skipped: there the second derivative jumps.
void check_derivatives(const NnKernel& k, int points, unsigned seed) {
  std::mt19937 rng(seed);
  const std::array<double, 3> step{1e-6, 1e-6, 1e-4};  // d, mu [m, rad] and v [m/s]
  int checked = 0, tries = 0;
  while (checked < points) {
    ASSERT_LT(++tries, 50 * points) << "almost every point is next to an ELU kink";
    const auto p = random_point(rng);
    if (k.model().activation == NnActivation::elu && k.kink_distance(p) < 1e-3) continue;
    const std::array<double, 3> z{p[0], p[1], p[2]};
    double v1 = 0;
    const Eigen::Vector3d g = ad_gradient(k, z, p[3], &v1);
    EXPECT_NEAR(v1, value(k, z, p[3]), 1e-14);
    Eigen::Vector3d g2;
    const Eigen::Matrix3d h = ad_hessian(k, z, p[3], &g2);
    EXPECT_LT((g - g2).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT((h - h.transpose()).cwiseAbs().maxCoeff(), 1e-10 * (1 + h.cwiseAbs().maxCoeff()));
    for (int i = 0; i < 3; ++i) {
      auto zp = z, zm = z;
      zp[i] += step[i];
      zm[i] -= step[i];
      const double fd = (value(k, zp, p[3]) - value(k, zm, p[3])) / (2 * step[i]);
      EXPECT_NEAR(g(i), fd, 1e-6 * (1 + std::abs(g(i)))) << "gradient " << i;
      const Eigen::Vector3d fdh = (ad_gradient(k, zp, p[3]) - ad_gradient(k, zm, p[3])) / (2 * step[i]);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(h(j, i), fdh(j), 1e-5 * (1 + std::abs(h(j, i)))) << "hessian " << j << "," << i;
    }
    // The derivative in kmax through the four-input forward pass.
    std::array<Ad1k, 4> x;
    for (int i = 0; i < 4; ++i) x[i] = Ad1k(p[i], 4, i);
    const Ad1k y = k.forward(x);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(y.derivatives()(i), g(i), 1e-12 * (1 + std::abs(g(i))));
    const double hk = 1e-7;
    const double fdk = (k.forward(p[0], p[1], p[2], p[3] + hk) - k.forward(p[0], p[1], p[2], p[3] - hk)) / (2 * hk);
    EXPECT_NEAR(y.derivatives()(3), fdk, 1e-5 * (1 + std::abs(fdk)));
    ++checked;
  }
}

TEST(NnKernel, AutoDiffDerivativesMatchFiniteDifferences) {
  for (NnActivation act : {NnActivation::elu, NnActivation::softplus, NnActivation::tanh}) {
    SCOPED_TRACE(activation_name(act));
    check_derivatives(NnKernel(random_model(act, 16, 3, 4)), 40, 5);
  }
}

TEST(NnKernel, FeaturesRelativeSpeedAndLogKmax) {
  NnModel m = random_model(NnActivation::elu, 16, 3, 10);
  m.features = {SpeedFeature::relative, KmaxFeature::log};
  m.input_min = {-0.3415, -0.2, 0.0, std::log(0.001)};
  m.input_max = {0.3415, 0.2, 1.0 + 1.0 / 134, std::log(0.1)};
  const NnKernel k(m);
  // The features: v / min(sqrt(a_max / kmax), v_cap) and ln(kmax), then normalised.
  const auto n = k.normalised_inputs({0.1, 0.05, 2.0, 0.1});
  EXPECT_NEAR(n[2], (2.0 / 4.0 - (1.0 + 1.0 / 134) / 2) / ((1.0 + 1.0 / 134) / 2), 1e-12);
  EXPECT_NEAR(n[3], 1.0, 1e-12);
  const auto capped = k.normalised_inputs({0.0, 0.0, 35.0, 0.001});  // sqrt(1600) > 35: the cap
  EXPECT_NEAR(capped[2], (1.0 - (1.0 + 1.0 / 134) / 2) / ((1.0 + 1.0 / 134) / 2), 1e-12);
  EXPECT_NEAR(capped[3], -1.0, 1e-12);
  check_derivatives(k, 40, 11);
  // Round trip of the feature names.
  const std::string path = temp_file("features.json");
  write_nn_model(m, path);
  const NnModel back = read_nn_model(path);
  EXPECT_EQ(back.features.speed, SpeedFeature::relative);
  EXPECT_EQ(back.features.kmax, KmaxFeature::log);
  EXPECT_EQ(NnKernel(back).forward(0.1, 0.02, 3.0, 0.02), k.forward(0.1, 0.02, 3.0, 0.02));
}

TEST(NnKernel, EluIsC1AcrossItsKink) {
  // One hidden neuron, pre-activation = d / 0.3415: value and slope continuous at d = 0,
  // the second derivative jumps from 1 (ELU branch e^x) to 0 (identity branch).
  NnModel m = random_model(NnActivation::elu, 1, 1, 6);
  m.layers[0].weights << 1, 0, 0, 0;
  m.layers[0].biases << 0;
  m.layers[1].weights << 1;
  m.layers[1].biases << 0;
  const NnKernel k(m);
  const double eps = 1e-9;
  const Eigen::Vector3d gl = ad_gradient(k, {-eps, 0, 10}, 0.01), gr = ad_gradient(k, {eps, 0, 10}, 0.01);
  EXPECT_NEAR(gl(0), gr(0), 1e-6);
  const Eigen::Matrix3d hl = ad_hessian(k, {-1e-6, 0, 10}, 0.01), hr = ad_hessian(k, {1e-6, 0, 10}, 0.01);
  // d2/dd2 of sigmoid(elu(d / 0.3415)): the ELU part contributes sigmoid'(0) / 0.3415^2 on the left only.
  EXPECT_NEAR(hl(0, 0) - hr(0, 0), 0.25 / (0.3415 * 0.3415), 1e-4);
}

// The committed model, found from this source file (tests/safeset/ -> the project root).
const std::string kCommitted = (fs::path(__FILE__).parent_path().parent_path().parent_path() / "models" / "nndk_elu_3x16.json").string();

TEST(NnKernel, CommittedModelLoadsAndHasExactDerivatives) {
  if (!fs::exists(kCommitted)) GTEST_SKIP() << kCommitted << " not present";
  const NnKernel k = NnKernel::load(kCommitted);
  EXPECT_EQ(k.model().activation, NnActivation::elu);
  EXPECT_EQ(k.model().hidden_layers(), 3);
  EXPECT_EQ(k.model().width(), 16);
  EXPECT_DOUBLE_EQ(k.cutoff(), 0.25);
  EXPECT_DOUBLE_EQ(k.kmax_min(), 0.001);
  EXPECT_DOUBLE_EQ(k.kmax_max(), 0.1);
  EXPECT_DOUBLE_EQ(k.model().lane.left, 1.25);
  // The trained lane: the training grid's d axis, the lane less the car's half-width.
  EXPECT_DOUBLE_EQ(k.d_max(), k.model().lane.left - k.model().car.half_width());
  EXPECT_DOUBLE_EQ(k.d_min(), -(k.model().lane.right - k.model().car.half_width()));
  k.require_smooth(kCommitted);
  check_derivatives(k, 40, 7);
  // Plausibility: the lane centre at a crawl is safe, far above the kernel's top speed is not.
  EXPECT_TRUE(k.is_safe(0.0, 0.0, 2.0, 0.01));
  EXPECT_FALSE(k.is_safe(0.0, 0.0, 30.0, 0.1));
  EXPECT_FALSE(k.is_safe(0.34, 0.2, 5.0, 0.01));  // at the lane edge, heading out
}

// --- bad files ----------------------------------------------------------------

std::string good_text() {
  const std::string path = temp_file("good.json");
  write_nn_model(random_model(NnActivation::elu, 5, 2, 8), path);
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = temp_file(name);
  std::ofstream(path) << text;
  return path;
}

void expect_input_error(const std::string& path, const std::string& pattern) {
  try {
    NnKernel::load(path);
    ADD_FAILURE() << path << " loaded, expected an error matching '" << pattern << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_TRUE(std::regex_search(msg, std::regex(pattern))) << msg << "\n  does not match: " << pattern;
  }
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(NnKernelFile, WrongVersion) {
  expect_input_error(write_text("v2.json", replace_once(good_text(), "\"version\": 1", "\"version\": 2")), "'version' is 2.*reads version 1");
}

TEST(NnKernelFile, WrongFormat) {
  expect_input_error(write_text("fmt.json", replace_once(good_text(), "advroad-nndk", "something-else")), "'format'.*not an advroad network");
}

TEST(NnKernelFile, WrongLayerShapes) {
  // Drop one weight from the first row of layer 1: its rows no longer agree.
  std::string text = good_text();
  const auto layer1 = text.find("\"shape\": [5, 5]");
  ASSERT_NE(layer1, std::string::npos);
  const auto row = text.find('[', text.find("\"weights\"", layer1) + 12);
  const auto comma = text.find(',', row);
  text.erase(row + 1, comma - row + 1);
  expect_input_error(write_text("rows.json", text), "layers\\[1\\]\\.weights.*rows have different lengths");
  // A bias vector of the wrong length.
  std::string t2 = good_text();
  const auto biases = t2.find("\"biases\": [", t2.find("\"shape\": [1, 5]"));
  t2.insert(biases + 11, "0.5, ");
  expect_input_error(write_text("bias.json", t2), "layers\\[2\\]\\.biases has 2 entries, expected 1");
  // A first layer that does not take the 4 inputs.
  std::string t3 = good_text();
  const auto w0 = t3.find('[', t3.find("\"weights\"")) + 1;
  const auto r0 = t3.find('[', w0) + 1;
  t3.erase(r0, t3.find(',', r0) - r0 + 1);
  expect_input_error(write_text("cols.json", t3), "layers\\[0\\].weights");
  // A shape entry that disagrees with the weights.
  expect_input_error(write_text("shape.json", replace_once(good_text(), "\"shape\": [5, 5]", "\"shape\": [5, 6]")),
                     "'layers\\[1\\]\\.shape' is \\[5,6\\] but the weights are 5 x 5");
}

TEST(NnKernelFile, NaNWeight) {
  std::string text = good_text();
  const auto w = text.find("\"weights\"");
  const auto first = text.find('[', text.find('[', w) + 1) + 1;
  text.replace(first, text.find(',', first) - first, "NaN");
  expect_input_error(write_text("nan.json", text), "NaN or infinite value.*finite");
  // null in place of a number (what some writers emit for NaN).
  std::string t2 = good_text();
  const auto f2 = t2.find('[', t2.find('[', t2.find("\"weights\"")) + 1) + 1;
  t2.replace(f2, t2.find(',', f2) - f2, "null");
  expect_input_error(write_text("null.json", t2), "layers\\[0\\]\\.weights\\[0\\]\\[0\\]' must be a number");
  // An overflowing literal.
  std::string t3 = good_text();
  const auto f3 = t3.find('[', t3.find('[', t3.find("\"weights\"")) + 1) + 1;
  t3.replace(f3, t3.find(',', f3) - f3, "1e999");
  expect_input_error(write_text("inf.json", t3), "finite");
}

TEST(NnKernelFile, MissingKey) {
  const std::string text = replace_once(good_text(), "\"cutoff\":", "\"cut_off\":");
  expect_input_error(write_text("nocut.json", text), "'cutoff' is missing");
  const std::string t2 = replace_once(good_text(), "\"min\":", "\"minimum\":");
  expect_input_error(write_text("nomin.json", t2), "'input_normalisation.min' is missing");
  const std::string t3 = replace_once(good_text(), "\"wheelbase\":", "\"wheel_base\":");
  expect_input_error(write_text("nowb.json", t3), "'kernels.vehicle.wheelbase' is missing");
  // The trained range: kmax and the lane (d).
  const std::string t4 = replace_once(good_text(), "\"kmax_range\":", "\"kmax_rang\":");
  expect_input_error(write_text("nokmax.json", t4), "'kmax_range' is missing");
  const std::string t5 = replace_once(good_text(), "\"d_range\":", "\"lane\":");
  expect_input_error(write_text("nod.json", t5), "'d_range' is missing");
}

TEST(NnKernelFile, TrainedLaneRoundTripsAndIsChecked) {
  NnModel m = random_model(NnActivation::elu, 3, 1, 5);
  m.d_min = -0.25;
  m.d_max = 0.3;
  const std::string path = temp_file("lane.json");
  write_nn_model(m, path);
  const NnKernel net = NnKernel::load(path);
  EXPECT_EQ(net.d_min(), -0.25);
  EXPECT_EQ(net.d_max(), 0.3);
  m.d_min = 0.1;  // the lane's centre line outside its own range
  EXPECT_THROW(validate(m, "m"), InputError);
}

TEST(NnKernelFile, NotFoundAndNotJson) {
  expect_input_error(temp_file("absent.json"), "not found");
  expect_input_error(write_text("trunc.json", good_text().substr(0, 200)), "not valid JSON at line");
}

TEST(NnKernelFile, ReluIsRefusedForTheNlp) {
  const std::string path = temp_file("relu.json");
  write_nn_model(random_model(NnActivation::relu, 4, 2, 9), path);
  const NnKernel k = NnKernel::load(path);  // loads: it can still be evaluated and measured
  try {
    k.require_smooth(path);
    ADD_FAILURE() << "ReLU accepted for the NLP";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("ReLU"), std::string::npos) << msg;
    EXPECT_NE(msg.find("NLP"), std::string::npos) << msg;
  }
}

TEST(NnKernelFile, UnknownFeature) {
  expect_input_error(write_text("feat.json", replace_once(good_text(), "\"v\": \"absolute\"", "\"v\": \"squared\"")),
                     "unknown speed feature 'squared'");
}

TEST(NnKernelFile, UnknownActivation) {
  expect_input_error(write_text("act.json", replace_once(good_text(), "\"ELU\"", "\"GELU\"")), "unknown activation 'GELU'");
}

}  // namespace
}  // namespace advroad
