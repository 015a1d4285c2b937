# 'controler' is not a key of the schema (plugin/scenario.hpp): the closest is 'controller'.
name: unknown-key
sumo:
  net: ../../../sumo_nets/city.net.xml
ego:
  route: [k0, k1]
controler:
  terminal: dd-adaptive
