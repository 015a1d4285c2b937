#pragma once
// The NNDK data set as contiguous libtorch tensors (internal to advroad_learn and its
// tests). Inputs are float32 (n, 4), already normalised; labels float32 (n).
#include <torch/torch.h>

#include <array>
#include <vector>

#include "learn/train.hpp"

namespace advroad::learn {

class Dataset {
 public:
  torch::Tensor train_x, train_y;
  torch::Tensor val_x, val_y;
  std::vector<torch::Tensor> test_x, test_y;  // one pair per test kernel
  std::vector<double> test_kmax;
  DatasetInfo info;
  // What the model file records about the kernels.
  NnModel meta;  // input_min/max, kmax range, lane, car, game, ts, grid; no layers
};

// Points of one kernel: the features of (d, mu, v, kmax) normalised with the
// features' (min, max), and labels; with extra_layer, one v layer at top + step
// labelled unsafe.
void kernel_points(const Kernel& k, bool extra_layer, const NnFeatures& features, const std::array<double, 4>& min,
                   const std::array<double, 4>& max, float* x, float* y);
std::int64_t kernel_point_count(const Kernel& k, bool extra_layer);

}  // namespace advroad::learn
