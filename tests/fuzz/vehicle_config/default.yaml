# Vehicle and input limits (SPEC section 2; the paper's Table "Model and Road
# Parameters", a 2005 BMW 320i). Every tool takes --vehicle FILE to override.
vehicle:
  wheelbase: 2.68        # L [m]
  rear_to_centre: 1.34   # l_r, rear axle to geometric centre [m] (= L/2)
  length: 4.52           # L_c [m]
  width: 1.817           # W_c [m]
  a_comb_max: 1.6        # a_max on sqrt(a_lat^2 + a_long^2) [m/s^2]
  delta_max: 0.6         # steering range +-delta_max [rad]
  accel_min: -1.6        # longitudinal input range [m/s^2]
  accel_max: 1.6
  mu_max: 0.2            # heading relative to the path, +-mu_max [rad]
  v_cap: 35.0            # speed cap of the kernel grid [m/s] (the reference's)
