name: routed
sumo:
  net: net.xml
ego:
  from: E0
  via: [E1]
  to: E2
  vclass: bus
