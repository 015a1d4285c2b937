# A YAML syntax error: the flow sequence on line 6 is never closed (yaml-cpp
# reports line 7, where it gives up looking for the closing bracket).
name: syntax
sumo:
  net: ../../../sumo_nets/city.net.xml
  routes: [../../../sumo_nets/city.rou.xml
ego:
  route: [k0, k1]
