# Country road of the paper (SPEC section 7): a town part at 50 km/h, then
# 80 km/h with sweeping bends and one tight turn; live background traffic.
# Short horizon with the braking-envelope terminal set (SPEC 8.1), which is never
# relaxed; the paper's five: --terminal, or advroad compare.
# The paper's long-horizon setting: advroad run scenarios/country.yaml --horizon-s 14
name: country
sumo:
  net: ../sumo_nets/country.net.xml
  routes: [../sumo_nets/country.rou.xml]
  step_length: 0.05
ego:
  id: ego
  route: [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12]
  lane: 0
  depart_pos: 5.0
  depart_speed: 0.0
  vehicle: ../config/vehicle.yaml
  plant: ../config/plant.yaml
controller:
  terminal: dd-envelope
  horizon_s: 2.0
  long_horizon_s: 14.0       # the paper's long horizon (advroad compare)
  config: ../config/mpc.yaml
  network: ../models/nndk_elu_3x16.json   # the NN kernel for --terminal nndk-adaptive
end:
  time_limit_s: 400.0
outputs:
  dir: ../out/country
  fcd: true
seed: 42
