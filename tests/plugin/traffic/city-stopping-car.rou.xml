<?xml version="1.0" encoding="UTF-8"?>
<!-- A car ahead of the ego that stops in the lane for 15 s, then drives on (with city.rou.xml's traffic). -->
<routes>
    <vType id="stopping" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" sigma="0"/>
    <vehicle id="stopping_car" type="stopping" route="city_route" depart="0.00" departPos="70" departSpeed="0">
        <stop lane="k0_0" endPos="120" duration="15"/>
    </vehicle>
</routes>
