# narrow.net.xml: one 200 m edge whose only lane is 1.5 m wide, narrower than the
# car (1.817 m wide, config/vehicle.yaml). Made with netconvert from
#   <node id="a" x="0" y="0"/> <node id="b" x="200" y="0"/>
#   <edge id="narrow" from="a" to="b" numLanes="1" speed="13.89" width="1.5"/>
name: narrow-lane
sumo:
  net: narrow.net.xml
ego:
  route: [narrow]
