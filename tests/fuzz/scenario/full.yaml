# Every key of the schema (plugin/scenario.hpp); the files are the fuzzer's stubs.
name: city
sumo:
  net: net.xml
  routes: [routes.xml]
  additional: add.xml
  step_length: 0.05
  args: [--no-warnings, "--seed", 7]
ego:
  id: ego
  route: [k0, k1, k2]
  lane: 0
  depart_pos: 5.0
  depart_speed: 0.0
  vehicle: vehicle.yaml
  plant: plant.yaml
controller:
  terminal: nndk-adaptive
  horizon_s: 2.0
  long_horizon_s: 9.0
  config: mpc.yaml
  lambda: 0.1
  network: network.json
end:
  edge: k2
  pos: 100.0
  time_limit_s: 300.0
outputs:
  dir: out/city
  fcd: true
seed: 42
