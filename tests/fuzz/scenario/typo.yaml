name: typo
sumo:
  net: net.xml
  step_lenght: 0.05
ego:
  route: [k0]
seed: 12345678901234567890
