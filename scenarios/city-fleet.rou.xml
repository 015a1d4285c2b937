<?xml version="1.0" encoding="UTF-8"?>
<!-- More traffic on city-signal.net.xml for scenarios/city-fleet.yaml, of city-signal.rou.xml's
     vType `car` (the size of config/vehicle.yaml, so that the fleet may drive any of them):
     a flow along the ego's route behind it, one the other way, and one from the side road
     into the ego's route, on top of city-signal.rou.xml's. -->
<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <flow id="main" type="car" route="city-signal_route" begin="6.00" end="3600.00" period="12.00" departSpeed="max"/>
    <flow id="back" type="car" route="city-signal_back" begin="2.00" end="3600.00" period="14.00" departSpeed="max"/>
    <flow id="side_in" type="car" begin="8.00" end="3600.00" period="25.00" departSpeed="max"><route edges="s_in k3 k4 k5 k6 k7"/></flow>
</routes>
