# truncated.net.xml ends in the middle of an element: SUMO refuses to load it.
name: truncated-net
sumo:
  net: truncated.net.xml
ego:
  route: [a]
