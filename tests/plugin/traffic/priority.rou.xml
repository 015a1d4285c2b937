<?xml version="1.0" encoding="UTF-8"?>
<!-- The major road's traffic at the priority junction (priority.*.xml): a car every 20 s
     each way, the two streams 10 s apart, at the road's speed; the ego crosses from
     the minor road. -->
<routes>
    <vType id="major" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" sigma="0"/>
    <route id="we" edges="major_we major_we_out"/>
    <route id="ew" edges="major_ew major_ew_out"/>
    <flow id="east" type="major" route="we" begin="0" end="200" period="20" departSpeed="max" departLane="0"/>
    <flow id="west" type="major" route="ew" begin="10" end="200" period="20" departSpeed="max" departLane="0"/>
</routes>
