<?xml version="1.0" encoding="UTF-8"?>
<!-- A car about 60 m ahead of the ego that never exceeds 4 m/s (with city.rou.xml's traffic). -->
<routes>
    <vType id="slow" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" maxSpeed="4" sigma="0"/>
    <vehicle id="slow_car" type="slow" route="city_route" depart="0.00" departPos="70" departSpeed="0"/>
</routes>
