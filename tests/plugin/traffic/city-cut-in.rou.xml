<?xml version="1.0" encoding="UTF-8"?>
<!-- A car that appears 12 m ahead of the ego on its lane at 8 m/s, 9 s after the start, while the
     ego drives at about 12.7 m/s on the free road (its front bumper then about 63 m along k0): far
     closer than the braking envelope allows at that speed (~50 m). SUMO's insertion checks are off,
     as for a car that cuts in from a lane SUMO does not model. -->
<routes>
    <vType id="cutter" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="4.5" emergencyDecel="9" maxSpeed="8" sigma="0"/>
    <route id="cut_in_route" edges="k0 k1 k2 k3 k4 k5 k6 k7"/>
    <vehicle id="cutter" type="cutter" route="cut_in_route" depart="9.00" departPos="80" departSpeed="8" departLane="0" insertionChecks="none"/>
</routes>
