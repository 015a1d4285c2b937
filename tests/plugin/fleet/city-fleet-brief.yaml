# scenarios/city-fleet.yaml's network and traffic for 20 simulated seconds at most, the
# ego stopping 60 m into k2: short enough for a share study in CI (advroad compare
# --shares); the share comes from the study.
name: city-fleet-brief
sumo:
  net: ../../../sumo_nets/city-signal.net.xml
  routes: [../../../sumo_nets/city-signal.rou.xml, ../../../scenarios/city-fleet.rou.xml]
  step_length: 0.05
ego:
  route: [k0, k1, k2, k3, k4, k5, k6, k7]
  vehicle: ../../../config/vehicle.yaml
  plant: ../../../config/plant.yaml
controller:
  terminal: dd-envelope
  horizon_s: 2.0
  config: ../../../config/mpc.yaml
fleet:
  share: 0.3
end:
  edge: k2
  pos: 60.0
  time_limit_s: 20.0
outputs:
  fcd: false
seed: 42
