vehicle: {wheelbase: .nan, length: 1e999, delta_max: 1.6, accel_min: 0, v_cap: "fast", mu_max: [0.2]}
