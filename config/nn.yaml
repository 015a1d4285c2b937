# Neural-network discriminating kernel (SPEC section 6): the network, its training
# and the kernels it learns. `advroad train --config FILE` reads this file; every key
# is checked (unknown keys are errors). The network, schedule, data and cut-off are the
# paper's base case; one deliberate difference, unsafe_weight (see docs/nndk.md):
# with plain cross-entropy (unsafe_weight 1) our network reaches the paper's accuracy
# but 10 times its false-positive rate at c = 0.25.
network:
  activation: ELU        # ELU | Softplus | Tanh | ReLU (ReLU trains, but the NLP refuses it)
  width: 16              # neurons per hidden layer
  depth: 3               # hidden layers
  dropout: 0.0           # training-only dropout before the last hidden activation (reference code: 0.5)
  speed_feature: absolute  # absolute: v (paper) | relative: v / v_top(kmax)
  kmax_feature: linear   # linear: kmax (paper) | log: ln(kmax)
training:
  epochs: 9
  batch: 1500            # points per Adam step
  learning_rate: 0.01    # Adam, initial
  lr_step_epochs: 3      # the learning rate is multiplied by lr_gamma every lr_step_epochs
  lr_gamma: 0.1
  validation_fraction: 0.05   # random split of the training kernels' points (95 / 5)
  seed: 3                # torch::manual_seed and the split; a run is reproducible from it
  threads: 2             # at::set_num_threads; results are bit-identical for a given count
  # Weight of the unsafe points in the cross-entropy (1: plain BCE, the paper's loss).
  # 12 puts the c = 0.25 boundary where a calibrated network says p = 0.8, which gives
  # the paper's low false-positive rate; see docs/nndk.md for both settings.
  unsafe_weight: 12.0
cutoff: 0.25             # safe iff h_nn >= cutoff (chosen for a low false-positive rate)
data:
  half_width: 1.25       # lane half-width of the training kernels [m] (SPEC section 2)
  game: disc             # disc (discriminating kernel) or robust
  # The 13 training kernels on the paper grid, one extra v layer above the top speed
  # labelled unsafe; the 2 test kernels on the grid with twice the points per axis.
  training_kmax: [0.1, 0.05, 0.04, 0.03, 0.02, 0.01, 0.005, 0.004, 0.003, 0.002, 0.0015, 0.00125, 0.001]
  test_kmax: [0.015, 0.0035]
  training_grid: [101, 81, 135]   # nd, nmu, nv
  test_grid: [201, 161, 270]
