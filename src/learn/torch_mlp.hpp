#pragma once
// The NNDK classifier as a libtorch module (internal to advroad_learn and its tests;
// the only header besides torch_dataset.hpp that includes libtorch).
//
// Dense layers are torch::nn::Linear modules (torch's initialisation, parameters and
// Adam), but their matrix products in training run through Eigen inside a custom
// autograd function (EigenLinear): this libtorch build uses the reference (netlib)
// BLAS, whose sgemm is several times slower than Eigen's for these small matrices.
// logits_reference() is the plain libtorch forward pass (torch::nn::functional), used
// by the tests to check both EigenLinear and the Eigen inference of safeset/nn_kernel.
#include <torch/torch.h>

#include <vector>

#include "safeset/nn_kernel.hpp"

namespace advroad::learn {

// y = x W^T + b with Eigen products (float32, row-major, single thread; the result
// does not depend on the thread count). Gradients for x (when it requires them), W, b.
struct EigenLinear : torch::autograd::Function<EigenLinear> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& weight,
                               const torch::Tensor& bias);
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx, torch::autograd::tensor_list grad);
};

torch::Tensor activate(NnActivation a, const torch::Tensor& x);

class MlpImpl : public torch::nn::Module {
 public:
  // dropout: probability on the last hidden layer's pre-activation, training mode only.
  MlpImpl(NnActivation activation, int width, int depth, double dropout = 0.0);

  // Pre-sigmoid output, (n, 1): Eigen-backed dense layers (training, evaluation).
  torch::Tensor logits(const torch::Tensor& x);
  // The same with torch::nn::functional::linear only (reference for tests).
  torch::Tensor logits_reference(const torch::Tensor& x);

  NnActivation activation() const { return activation_; }
  const std::vector<torch::nn::Linear>& layers() const { return layers_; }
  // Weights and biases as doubles (activation included; normalisation not).
  std::vector<NnLayer> export_layers() const;

 private:
  NnActivation activation_;
  double dropout_;
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(Mlp);

}  // namespace advroad::learn
