# traffic.yield_gap_s must be a time gap >= 0.
name: negative-yield-gap
sumo:
  net: ../../../sumo_nets/city.net.xml
ego:
  route: [k0, k1]
traffic:
  yield_gap_s: -1.5
