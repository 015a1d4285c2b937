# The city road among traffic (SPEC 8.2): city-signal.net.xml (the city with a traffic
# light at the side-road junction, red for the ego until t = 45 s), its background
# traffic, a car that stops in the lane for 10 s, and a leader that brakes at 9 m/s^2
# (its emergency deceleration) for a stop after the light. The braking-envelope
# terminal set at 2 s: it alone holds the leader's worst-case stop as an obstacle
# (SPEC 8.2); with dd-adaptive's 2 s the ego runs into the queue behind the stopping car.
name: city-traffic
sumo:
  net: ../sumo_nets/city-signal.net.xml
  routes: [../sumo_nets/city-signal.rou.xml, city-traffic.rou.xml]
  additional: [city-traffic.tls.add.xml]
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
end:
  time_limit_s: 300.0
traffic:
  leader_decel: emergency
outputs:
  dir: ../out/city-traffic
  fcd: true
seed: 42
