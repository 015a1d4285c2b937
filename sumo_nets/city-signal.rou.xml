<?xml version="1.0" encoding="UTF-8"?>
<!-- city-signal road background traffic: written by make_roads.py. The plugin adds `ego` on city-signal_route. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="car" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="4.5" sigma="0.5" speedDev="0.1"/>
    <route id="city-signal_route" edges="k0 k1 k2 k3 k4 k5 k6 k7"/>
    <route id="city-signal_back" edges="-k7 -k6 -k5 -k4 -k3 -k2 -k1 -k0"/>
    <vehicle id="ahead0" type="car" route="city-signal_route" depart="0.00" departPos="90" departSpeed="0"/>
    <vehicle id="ahead1" type="car" route="city-signal_route" depart="0.00" departPos="140" departSpeed="0"/>
    <vehicle id="oncoming_k5" type="car" depart="0.00" departPos="30" departSpeed="max"><route edges="-k5 -k4 -k3 -k2 -k1 -k0"/></vehicle>
    <flow id="oncoming" type="car" route="city-signal_back" begin="0.00" end="3600.00" period="20.00" departSpeed="max"/>
    <flow id="side_right_turn" type="car" begin="3.00" end="3600.00" period="40.00" departSpeed="max"><route edges="s_in k3 k4 k5 k6 k7"/></flow>
    <flow id="side_left_turn" type="car" begin="10.00" end="3600.00" period="45.00" departSpeed="max"><route edges="s_in -k2 -k1 -k0"/></flow>
    <flow id="oncoming_into_side" type="car" begin="12.00" end="3600.00" period="60.00" departSpeed="max"><route edges="-k7 -k6 -k5 -k4 -k3 s_out"/></flow>
    <flow id="followers" type="car" route="city-signal_route" begin="15.00" end="3600.00" period="30.00" departSpeed="max"/>
    <flow id="followers_into_side" type="car" begin="40.00" end="3600.00" period="70.00" departSpeed="max"><route edges="k0 k1 k2 s_out"/></flow>
</routes>
