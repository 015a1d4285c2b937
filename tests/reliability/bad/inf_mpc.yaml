# An MPC weight that is infinite.
mpc:
  weights:
    q_d: .inf
