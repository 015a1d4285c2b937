# controller.horizon_s must be a number.
name: wrong-type
sumo:
  net: ../../../sumo_nets/city.net.xml
ego:
  route: [k0, k1]
controller:
  horizon_s: two
