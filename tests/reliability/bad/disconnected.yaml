# k0 does not lead to k2 (k1 lies between): the route is not connected.
name: disconnected
sumo:
  net: ../../../sumo_nets/city.net.xml
ego:
  route: [k0, k2]
outputs:
  fcd: true
