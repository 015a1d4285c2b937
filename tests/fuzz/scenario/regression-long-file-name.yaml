# Every key of the schema (plugin/scenario.hpp); the files are the f}zzer's stubs.
name: city
sumo:
  net: 'net.xml
  routes: [routes.xml]
  additioÿÿÿÿÿÿÿÿ.xml
  step_length: 0.05
  args: [--no-warniogs, "--seed", 7]
ego:
  id: ego
  route: [k0, k1, k2]
  ÄÄÄÄÄÄÄÄÄÄÄÄlane: 0
  depart_pos: 5.0
  dep-.infart_speed: 0.0
  vehicle: 
  depart_pos: 5.0
  depart_speed: 0.0
  vehicle: vehicl-0
g/v  vehiclewarnings, "--seed", 7]
ego:
  id: ego
  route: [k0, k1, k2]
  lane: 0
  depart_pos: 5.0
  depart_speed: 0.0
  vehicle: vehicle.yaml
  plant: pldaptve
  ime_limit_s none, 00
