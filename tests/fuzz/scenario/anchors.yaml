name: &n anchors
sumo: &s
  net: net.xml
ego:
  route: [*n, *n]
  vehicle: vehicle.yaml
controller: {horizon_s: 14, long_horizon_s: .inf}
outputs: *s
? [complex, key]
: value
