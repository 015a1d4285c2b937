# sumo.net names a file that does not exist.
name: missing-net
sumo:
  net: no-such.net.xml
ego:
  route: [k0, k1]
