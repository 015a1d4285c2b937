#pragma once
// Configuration of the NNDK training (config/nn.yaml): network, training schedule,
// cut-off and the kernels to learn. Plain data, no libtorch.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "safeset/kernel_grid.hpp"
#include "safeset/nn_kernel.hpp"

namespace advroad::learn {

struct NetworkConfig {
  NnActivation activation = NnActivation::elu;
  int width = 16;  // neurons per hidden layer
  int depth = 3;   // hidden layers
  NnFeatures features;  // the paper's: absolute v, linear kmax
  // Dropout probability on the last hidden layer's pre-activation during training
  // (the reference implementation's ELU network has 0.5 there; the paper does not
  // mention it). 0: none. Inference never drops.
  double dropout = 0.0;
};

struct TrainingConfig {
  int epochs = 9;
  int batch = 1500;
  double learning_rate = 0.01;
  int lr_step_epochs = 3;  // StepLR: lr *= lr_gamma every lr_step_epochs epochs
  double lr_gamma = 0.1;
  double validation_fraction = 0.05;
  std::uint64_t seed = 1;
  int threads = 2;
  // Weight of the unsafe (label 0) points in the cross-entropy, relative to the safe
  // ones; > 1 moves the decision boundary into the kernel (fewer false positives at
  // the fixed cut-off). 1: plain binary cross-entropy.
  double unsafe_weight = 1.0;
};

struct DataConfig {
  double half_width = 1.25;
  Game game = Game::disc;
  std::vector<double> training_kmax{0.1, 0.05, 0.04, 0.03, 0.02, 0.01, 0.005, 0.004, 0.003, 0.002, 0.0015, 0.00125, 0.001};
  std::vector<double> test_kmax{0.015, 0.0035};
  std::array<int, 3> training_grid{101, 81, 135};
  std::array<int, 3> test_grid{201, 161, 270};
};

struct NnConfig {
  NetworkConfig network;
  TrainingConfig training;
  double cutoff = 0.25;
  DataConfig data;
};

// Reads and checks the file (unknown keys, ranges); InputError names file and key.
NnConfig load_nn_config(const std::string& path);
// Range checks of a config built in code; InputError naming `origin`.
void validate(const NnConfig& config, const std::string& origin);
// config/nn.yaml of the source tree.
std::string default_nn_config_file();

// "ELU 3x16".
std::string variant_name(const NetworkConfig& n);

}  // namespace advroad::learn
