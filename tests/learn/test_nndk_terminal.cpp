// The MPC adapter (mpc/nndk_terminal): the network as a SmoothTerminalFunction with
// exact derivatives, ReLU refused, and the kmax rule. No libtorch needed.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "model/error.hpp"
#include "mpc/nndk_terminal.hpp"

namespace advroad {
namespace {

namespace fs = std::filesystem;

NnModel small_model(NnActivation act) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  NnModel m;
  m.activation = act;
  const int shapes[4][2] = {{16, 4}, {16, 16}, {16, 16}, {1, 16}};
  for (const auto& s : shapes) {
    NnLayer l;
    l.weights = Eigen::MatrixXd::NullaryExpr(s[0], s[1], [&] { return u(rng); });
    l.biases = Eigen::VectorXd::NullaryExpr(s[0], [&] { return u(rng) / 3; });
    m.layers.push_back(l);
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

std::string write_model(const NnModel& m, const std::string& name) {
  const std::string path = ::testing::TempDir() + "advroad_nndk_" + name;
  write_nn_model(m, path);
  return path;
}

TEST(NndkTerminal, ValueGradientAndHessianAreExact) {
  for (NnActivation act : {NnActivation::elu, NnActivation::tanh, NnActivation::softplus}) {
    const std::string path = write_model(small_model(act), std::string(activation_name(act)) + ".json");
    const auto h = load_nndk_terminal(path);
    const NnKernel net = NnKernel::load(path);
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> d(-0.3, 0.3), mu(-0.18, 0.18), v(0.5, 30), k(0.001, 0.1);
    for (int i = 0; i < 30; ++i) {
      const TerminalPoint z{d(rng), mu(rng), v(rng)};
      const double kmax = k(rng);
      if (act == NnActivation::elu && net.kink_distance({z[0], z[1], z[2], kmax}) < 1e-3) continue;
      Eigen::Vector3d g;
      Eigen::Matrix3d H;
      const double value = h->evaluate(z, kmax, &g, &H);
      EXPECT_DOUBLE_EQ(value, net.forward(z, kmax));
      EXPECT_DOUBLE_EQ(h->evaluate(z, kmax, nullptr, nullptr), value);
      const double steps[3] = {1e-6, 1e-6, 1e-4};
      for (int j = 0; j < 3; ++j) {
        TerminalPoint zp = z, zm = z;
        zp[j] += steps[j];
        zm[j] -= steps[j];
        Eigen::Vector3d gp, gm;
        const double fp = h->evaluate(zp, kmax, &gp, nullptr), fm = h->evaluate(zm, kmax, &gm, nullptr);
        EXPECT_NEAR(g(j), (fp - fm) / (2 * steps[j]), 1e-6 * (1 + std::abs(g(j))));
        const Eigen::Vector3d col = (gp - gm) / (2 * steps[j]);
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(H(r, j), col(r), 1e-5 * (1 + std::abs(H(r, j))));
      }
      Eigen::Matrix3d H_only;
      h->evaluate(z, kmax, nullptr, &H_only);
      EXPECT_EQ(H_only, H);
    }
  }
}

TEST(NndkTerminal, ReluAndBadFilesAreRefused) {
  const std::string relu = write_model(small_model(NnActivation::relu), "relu.json");
  try {
    load_nndk_terminal(relu);
    ADD_FAILURE() << "ReLU network accepted as a terminal constraint";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(relu), std::string::npos) << msg;
    EXPECT_NE(msg.find("ReLU"), std::string::npos) << msg;
  }
  EXPECT_THROW(load_nndk_terminal(::testing::TempDir() + "advroad_nndk_absent.json"), InputError);
}

// nndk_network_use is the rule the controller runs (terminal_nndk.cpp).
TEST(NndkTerminal, KmaxRuleRaisesSmallValuesAndRefusesLargeOnes) {
  const auto net = load_nndk_network(write_model(small_model(NnActivation::elu), "range.json"));
  EXPECT_EQ(net->kmax_min(), 0.001);
  EXPECT_EQ(net->kmax_max(), 0.1);
  EXPECT_EQ(net->cutoff(), 0.25);
  const double hw = VehicleParams{}.half_width();  // 0.9085 m
  const LaneWidths trained{1.25, 1.25};
  auto kmax_of = [&](double kmax) { return nndk_network_use(*net, kmax, trained, hw, false); };
  EXPECT_EQ(kmax_of(0.0).kmax, 0.001);  // straight road: raised (conservative)
  EXPECT_EQ(kmax_of(0.0005).kmax, 0.001);
  EXPECT_EQ(kmax_of(0.02).kmax, 0.02);
  EXPECT_EQ(kmax_of(0.1).kmax, 0.1);
  EXPECT_EQ(kmax_of(0.1).fallback, NetworkFallback::none);
  EXPECT_EQ(kmax_of(0.11).fallback, NetworkFallback::kmax_above_range);  // beyond training: Z_DD
  EXPECT_EQ(nndk_network_use(*net, 0.02, trained, hw, true).fallback, NetworkFallback::relaxed);
}

// The trained lane: the network's d_{N+1} is kept inside it in a lane as wide or wider
// (the bundled lanes' 1.5 m half-width allow d up to +-0.59 m); a lane narrower on
// either side is Z_DD.
TEST(NndkTerminal, TrainedLaneBoundsDAndRefusesNarrowerLanes) {
  const auto net = load_nndk_network(write_model(small_model(NnActivation::elu), "lane.json"));
  EXPECT_EQ(net->d_min(), -0.3415);
  EXPECT_EQ(net->d_max(), 0.3415);
  const double hw = VehicleParams{}.half_width();
  for (const LaneWidths lane : {LaneWidths{1.25, 1.25}, LaneWidths{1.5, 1.5}, LaneWidths{1.25, 2.0}}) {
    const NetworkUse use = nndk_network_use(*net, 0.02, lane, hw, false);
    EXPECT_EQ(use.fallback, NetworkFallback::none) << lane.left << " " << lane.right;
    EXPECT_EQ(use.d_lower, -0.3415);
    EXPECT_EQ(use.d_upper, 0.3415);
  }
  for (const LaneWidths lane : {LaneWidths{1.2, 1.5}, LaneWidths{1.5, 1.2}, LaneWidths{1.1, 1.1}})
    EXPECT_EQ(nndk_network_use(*net, 0.02, lane, hw, false).fallback, NetworkFallback::narrower_lane)
        << lane.left << " " << lane.right;
  // kmax is checked first.
  EXPECT_EQ(nndk_network_use(*net, 0.2, LaneWidths{1.1, 1.1}, hw, false).fallback, NetworkFallback::kmax_above_range);
}

TEST(NndkTerminal, FallbackNamesRoundTrip) {
  for (NetworkFallback r : {NetworkFallback::none, NetworkFallback::kmax_above_range, NetworkFallback::narrower_lane,
                            NetworkFallback::relaxed, NetworkFallback::solve_failed})
    EXPECT_EQ(parse_network_fallback(network_fallback_name(r)), r);
  EXPECT_EQ(parse_network_fallback("what"), NetworkFallback::none);
}

TEST(NndkTerminal, CommittedModelIsUsable) {
  const fs::path model = fs::path(__FILE__).parent_path().parent_path().parent_path() / "models" / "nndk_elu_3x16.json";
  if (!fs::exists(model)) GTEST_SKIP() << model << " not present";
  const auto net = load_nndk_network(model.string());
  Eigen::Vector3d g;
  Eigen::Matrix3d H;
  const double h = net->evaluate({0.0, 0.0, 3.0}, 0.02, &g, &H);
  EXPECT_GE(h, net->cutoff());  // slow, centred, aligned: safe
  EXPECT_TRUE(g.allFinite());
  EXPECT_TRUE(H.allFinite());
  EXPECT_LT(net->evaluate({0.0, 0.0, 30.0}, 0.05, nullptr, nullptr), net->cutoff());  // far above sqrt(a_max / kmax) = 5.7 m/s
}

}  // namespace
}  // namespace advroad
