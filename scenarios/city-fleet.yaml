# A fleet on the city road (scenario key `fleet`): city-signal.net.xml (the city with
# a traffic light at the side-road junction) with its background traffic and more
# (city-fleet.rou.xml), all of vType `car`, the size of config/vehicle.yaml. The
# controller drives the ego and the share 0.3 of the departing cars, each along its
# own route, with dd-envelope at 2 s (the set that holds a leader's worst-case stop,
# SPEC 8.2); every other vehicle, controlled or not, is its traffic.
# `advroad run --fleet-share S` runs it with another share.
name: city-fleet
sumo:
  net: ../sumo_nets/city-signal.net.xml
  routes: [../sumo_nets/city-signal.rou.xml, city-fleet.rou.xml]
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
  config: ../config/mpc.yaml
fleet:
  share: 0.3
end:
  time_limit_s: 300.0
traffic:
  leader_decel: emergency
outputs:
  dir: ../out/city-fleet
  fcd: false
seed: 42
