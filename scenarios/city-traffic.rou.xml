<?xml version="1.0" encoding="UTF-8"?>
<!-- city-traffic.yaml's cars ahead of the ego (with city-signal.rou.xml's traffic): one that
     stops in the lane for 10 s, and the ego's first leader, which drives as its own decel the
     most it can brake (9 m/s^2, the leader's worst case the ego assumes) and so stops for its
     stop after the light as late and as hard as that. -->
<routes>
    <vType id="stopping" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" sigma="0"/>
    <vType id="hard_braking" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="9" emergencyDecel="9" sigma="0"/>
    <vehicle id="hard_braker" type="hard_braking" route="city-signal_route" depart="0.00" departPos="40" departSpeed="0">
        <stop lane="k3_0" endPos="60" duration="3"/>
    </vehicle>
    <vehicle id="stopping_car" type="stopping" route="city-signal_route" depart="0.00" departPos="70" departSpeed="0">
        <stop lane="k0_0" endPos="120" duration="10"/>
    </vehicle>
</routes>
