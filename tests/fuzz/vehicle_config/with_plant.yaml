vehicle:
  wheelbase: 2.7
  width: 1.9
  accel_min: -3
  accel_max: 2
  mu_max: 0.3
plant:
  anything: 1
