// The Eigen inference of safeset/nn_kernel against libtorch's own forward pass, and
// the Eigen-backed dense layer used in training against torch's linear.
#include <gtest/gtest.h>

#include <random>

#include "learn/torch_mlp.hpp"
#include "safeset/nn_kernel.hpp"

namespace advroad::learn {
namespace {

const std::array<double, 4> kMin{-0.3415, -0.2, 0.0, 0.001};
const std::array<double, 4> kMax{0.3415, 0.2, 35.26, 0.1};

NnModel export_model(Mlp& net) {
  NnModel m;
  m.activation = net->activation();
  m.layers = net->export_layers();
  m.input_min = kMin;
  m.input_max = kMax;
  m.kmax_min = kMin[3];
  m.kmax_max = kMax[3];
  m.d_min = kMin[0];
  m.d_max = kMax[0];
  m.training_grid = {101, 81, 135};
  return m;
}

// n raw points (slightly beyond the training box too) and their normalised copy.
void random_points(int n, unsigned seed, Eigen::Matrix<double, 4, Eigen::Dynamic>& raw, torch::Tensor& normalised) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.1, 1.1);
  raw.resize(4, n);
  normalised = torch::empty({n, 4}, torch::kDouble);
  auto acc = normalised.accessor<double, 2>();
  for (int c = 0; c < n; ++c)
    for (int i = 0; i < 4; ++i) {
      const double xn = u(rng);
      const double mid = (kMin[i] + kMax[i]) / 2, half = (kMax[i] - kMin[i]) / 2;
      raw(i, c) = mid + half * xn;
      acc[c][i] = (raw(i, c) - (kMin[i] + half)) / half;  // exactly what NnKernel computes
    }
}

struct Shape {
  NnActivation activation;
  int width, depth;
};

class EigenVsTorch : public ::testing::TestWithParam<Shape> {};

TEST_P(EigenVsTorch, InferenceEqualsLibtorchForward) {
  const Shape s = GetParam();
  torch::manual_seed(11);
  Mlp net(s.activation, s.width, s.depth);
  // Larger weights than the initialisation so that every activation regime is used.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : net->parameters()) p.mul_(2.0);
  }
  const NnKernel kernel(export_model(net));
  Eigen::Matrix<double, 4, Eigen::Dynamic> raw;
  torch::Tensor xn;
  random_points(2000, 12, raw, xn);

  torch::NoGradGuard no_grad;
  // float32 network, as trained: agreement to float rounding.
  const torch::Tensor p32 = torch::sigmoid(net->logits_reference(xn.to(torch::kFloat))).view(-1).to(torch::kDouble);
  // The same network in double precision: agreement to double rounding.
  Mlp net64(s.activation, s.width, s.depth);
  net64->to(torch::kDouble);
  for (std::size_t l = 0; l < net->layers().size(); ++l) {
    net64->layers()[l]->weight.copy_(net->layers()[l]->weight.to(torch::kDouble));
    net64->layers()[l]->bias.copy_(net->layers()[l]->bias.to(torch::kDouble));
  }
  const torch::Tensor p64 = torch::sigmoid(net64->logits_reference(xn)).view(-1);
  const Eigen::VectorXd batch = kernel.forward_batch(raw);
  double worst32 = 0, worst64 = 0;
  for (int c = 0; c < raw.cols(); ++c) {
    const double eigen = kernel.forward(raw(0, c), raw(1, c), raw(2, c), raw(3, c));
    worst32 = std::max(worst32, std::abs(eigen - p32[c].item<double>()));
    worst64 = std::max(worst64, std::abs(eigen - p64[c].item<double>()));
    EXPECT_NEAR(batch(c), eigen, 1e-12);
  }
  EXPECT_LT(worst32, 1e-6) << "Eigen (double) vs libtorch float32 forward";
  EXPECT_LT(worst64, 1e-12) << "Eigen vs libtorch float64 forward";
}

INSTANTIATE_TEST_SUITE_P(Networks, EigenVsTorch,
                         ::testing::Values(Shape{NnActivation::elu, 16, 3}, Shape{NnActivation::relu, 16, 3},
                                           Shape{NnActivation::softplus, 16, 3}, Shape{NnActivation::tanh, 16, 3},
                                           Shape{NnActivation::elu, 8, 2}, Shape{NnActivation::elu, 32, 6}),
                         [](const auto& info) {
                           return std::string(activation_name(info.param.activation)) + "_" + std::to_string(info.param.depth) +
                                  "x" + std::to_string(info.param.width);
                         });

TEST(EigenLinear, ValuesAndGradientsEqualTorchLinear) {
  torch::manual_seed(3);
  for (const auto& [rows, in, out] :
       std::vector<std::array<int, 3>>{{1500, 4, 16}, {1500, 16, 16}, {37, 16, 1}, {5, 128, 128}, {1500, 128, 128}, {1000, 64, 64}}) {
    const torch::Tensor x0 = torch::randn({rows, in});
    const torch::Tensor w0 = torch::randn({out, in}), b0 = torch::randn({out});
    const torch::Tensor g = torch::randn({rows, out});
    auto run = [&](bool eigen) {
      torch::Tensor x = x0.clone().requires_grad_(true), w = w0.clone().requires_grad_(true), b = b0.clone().requires_grad_(true);
      const torch::Tensor y = eigen ? EigenLinear::apply(x, w, b) : torch::nn::functional::linear(x, w, b);
      (y * g).sum().backward();
      return std::array<torch::Tensor, 4>{y.detach(), x.grad(), w.grad(), b.grad()};
    };
    const auto a = run(true), r = run(false);
    for (int i = 0; i < 4; ++i)
      EXPECT_TRUE(torch::allclose(a[i], r[i], 1e-5, 1e-4)) << "tensor " << i << " of " << rows << "x" << in << "->" << out;
  }
  // Wide layers split the rows into blocks processed in parallel: the result does not
  // depend on the thread count.
  {
    const torch::Tensor x0 = torch::randn({1500, 128}), w0 = torch::randn({128, 128}), b0 = torch::randn({128});
    const torch::Tensor g = torch::randn({1500, 128});
    auto run = [&](int threads) {
      const int previous = at::get_num_threads();
      at::set_num_threads(threads);
      torch::Tensor x = x0.clone().requires_grad_(true), w = w0.clone().requires_grad_(true), b = b0.clone().requires_grad_(true);
      const torch::Tensor y = EigenLinear::apply(x, w, b);
      (y * g).sum().backward();
      at::set_num_threads(previous);
      return std::array<torch::Tensor, 4>{y.detach(), x.grad(), w.grad(), b.grad()};
    };
    const auto one = run(1), two = run(2);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(torch::equal(one[i], two[i])) << "tensor " << i;
  }
  // No gradient is formed for an input that does not require one (the first layer).
  const torch::Tensor x = torch::randn({8, 4});
  const torch::Tensor w = torch::randn({3, 4}).requires_grad_(true), b = torch::randn({3}).requires_grad_(true);
  EigenLinear::apply(x, w, b).sum().backward();
  EXPECT_FALSE(x.grad().defined());
  EXPECT_TRUE(w.grad().defined());
}

TEST(Mlp, EigenBackedForwardEqualsReference) {
  torch::manual_seed(5);
  for (NnActivation a : {NnActivation::elu, NnActivation::softplus, NnActivation::tanh, NnActivation::relu}) {
    Mlp net(a, 16, 3);
    const torch::Tensor x = torch::rand({4000, 4}) * 2 - 1;
    torch::NoGradGuard no_grad;
    EXPECT_TRUE(torch::allclose(net->logits(x), net->logits_reference(x), 1e-5, 1e-5)) << activation_name(a);
  }
}

}  // namespace
}  // namespace advroad::learn
