# The city road's first 220 m (to the first bend's end) behind a car that stops in the lane for 15 s,
# with the bundled background traffic; the braking-envelope terminal set at 2 s.
name: city-stopping-car
sumo:
  net: ../../../sumo_nets/city.net.xml
  routes: [../../../sumo_nets/city.rou.xml, city-stopping-car.rou.xml]
ego:
  route: [k0, k1, k2, k3, k4, k5, k6, k7]
  vehicle: ../../../config/vehicle.yaml
  plant: ../../../config/plant.yaml
controller:
  terminal: dd-envelope
  horizon_s: 2.0
  config: ../../../config/mpc.yaml
end:
  edge: k2
  pos: 30
  time_limit_s: 150
outputs:
  fcd: false
