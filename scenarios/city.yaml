# City road of the paper (SPEC section 7): two 90-degree bends, then a 45-degree
# bend, 50 km/h, a priority junction with a side road; live background traffic.
# Short horizon with the braking-envelope terminal set (SPEC 8.1), which is never
# relaxed; the paper's five: --terminal, or advroad compare.
# The paper's long-horizon setting: advroad run scenarios/city.yaml --horizon-s 9
name: city
sumo:
  net: ../sumo_nets/city.net.xml
  routes: [../sumo_nets/city.rou.xml]
  step_length: 0.05
ego:
  id: ego
  route: [k0, k1, k2, k3, k4, k5, k6, k7]
  lane: 0
  depart_pos: 5.0
  depart_speed: 0.0
  vehicle: ../config/vehicle.yaml
  plant: ../config/plant.yaml
controller:
  terminal: dd-envelope
  horizon_s: 2.0
  long_horizon_s: 9.0       # the paper's long horizon (advroad compare)
  config: ../config/mpc.yaml
  network: ../models/nndk_elu_3x16.json   # the NN kernel for --terminal nndk-adaptive
end:
  time_limit_s: 300.0
outputs:
  dir: ../out/city
  fcd: true
seed: 42
