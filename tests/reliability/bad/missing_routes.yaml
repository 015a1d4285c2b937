# sumo.routes lists a file that does not exist.
name: missing-routes
sumo:
  net: ../../../sumo_nets/city.net.xml
  routes: [../../../sumo_nets/city.rou.xml, no-such.rou.xml]
ego:
  route: [k0, k1]
