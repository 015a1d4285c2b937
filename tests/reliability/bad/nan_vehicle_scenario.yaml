# The ego's vehicle file has a NaN parameter.
name: nan-vehicle
sumo:
  net: ../../../sumo_nets/city.net.xml
ego:
  route: [k0, k1]
  vehicle: nan_vehicle.yaml
