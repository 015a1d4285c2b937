# A quick NNDK run for the CLI tests: the paper's setup on small grids, 2 epochs.
network:
  activation: ELU
  width: 16
  depth: 3
training:
  epochs: 2
  batch: 1500
  learning_rate: 0.01
  lr_step_epochs: 1
  lr_gamma: 0.1
  validation_fraction: 0.05
  seed: 3
  threads: 2
cutoff: 0.25
data:
  half_width: 1.25
  game: disc
  training_kmax: [0.1, 0.05, 0.04, 0.03, 0.02, 0.01, 0.005, 0.004, 0.003, 0.002, 0.0015, 0.00125, 0.001]
  test_kmax: [0.015, 0.0035]
  training_grid: [21, 17, 27]
  test_grid: [41, 33, 54]
