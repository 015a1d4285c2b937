# The ego route names an edge that the network does not have (found once SUMO has
# loaded the network, before the ego is inserted).
name: unknown-edge
sumo:
  net: ../../../sumo_nets/city.net.xml
ego:
  route: [k0, k1, nowhere]
outputs:
  fcd: true
