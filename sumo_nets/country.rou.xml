<?xml version="1.0" encoding="UTF-8"?>
<!-- country road background traffic: written by make_roads.py. The plugin adds `ego` on country_route. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="car" vClass="passenger" length="4.52" width="1.817" minGap="2.5" accel="2.6" decel="4.5" sigma="0.5" speedDev="0.1"/>
    <route id="country_route" edges="c0 c1 c2 c3 c4 c5 c6 c7 c8 c9 c10 c11 c12"/>
    <route id="country_back" edges="-c12 -c11 -c10 -c9 -c8 -c7 -c6 -c5 -c4 -c3 -c2 -c1 -c0"/>
    <vehicle id="ahead0" type="car" route="country_route" depart="0.00" departPos="90" departSpeed="0"/>
    <vehicle id="ahead1" type="car" route="country_route" depart="0.00" departPos="150" departSpeed="0"/>
    <vehicle id="oncoming_c2" type="car" depart="0.00" departPos="20" departSpeed="max"><route edges="-c2 -c1 -c0"/></vehicle>
    <vehicle id="oncoming_c8" type="car" depart="0.00" departPos="50" departSpeed="max"><route edges="-c8 -c7 -c6 -c5 -c4 -c3 -c2 -c1 -c0"/></vehicle>
    <flow id="oncoming_far" type="car" route="country_back" begin="0.00" end="3600.00" period="25.00" departSpeed="max"/>
    <flow id="oncoming_town" type="car" begin="5.00" end="3600.00" period="30.00" departSpeed="max"><route edges="-c4 -c3 -c2 -c1 -c0"/></flow>
    <flow id="followers" type="car" route="country_route" begin="20.00" end="3600.00" period="35.00" departSpeed="max"/>
</routes>
