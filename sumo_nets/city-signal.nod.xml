<?xml version="1.0" encoding="UTF-8"?>
<!-- city-signal road: written by make_roads.py -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="kn0" x="0.000000" y="0.000000" type="dead_end"/>
    <node id="kn1" x="150.000000" y="0.000000" type="priority"/>
    <node id="kn2" x="175.000000" y="25.000000" type="priority"/>
    <node id="kn3" x="175.000000" y="145.000000" type="traffic_light"/>
    <node id="kn4" x="175.000000" y="245.000000" type="priority"/>
    <node id="kn5" x="205.000000" y="275.000000" type="priority"/>
    <node id="kn6" x="355.000000" y="275.000000" type="priority"/>
    <node id="kn7" x="379.748737" y="285.251263" type="priority"/>
    <node id="kn8" x="485.814755" y="391.317280" type="dead_end"/>
    <node id="sn_end" x="325.000000" y="145.000000" type="dead_end"/>
</nodes>
