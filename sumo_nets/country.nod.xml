<?xml version="1.0" encoding="UTF-8"?>
<!-- country road: written by make_roads.py -->
<nodes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/nodes_file.xsd">
    <node id="cn0" x="0.000000" y="0.000000" type="dead_end"/>
    <node id="cn1" x="200.000000" y="0.000000" type="priority"/>
    <node id="cn2" x="260.000000" y="16.076952" type="priority"/>
    <node id="cn3" x="389.903811" y="91.076952" type="priority"/>
    <node id="cn4" x="477.977172" y="110.602346" type="priority"/>
    <node id="cn5" x="627.406377" y="97.528984" type="priority"/>
    <node id="cn6" x="891.699248" y="168.346046" type="priority"/>
    <node id="cn7" x="1055.529657" y="283.061333" type="priority"/>
    <node id="cn8" x="1279.697041" y="332.758046" type="priority"/>
    <node id="cn9" x="1427.418204" y="306.710819" type="priority"/>
    <node id="cn10" x="1485.341001" y="347.268798" type="priority"/>
    <node id="cn11" x="1528.753045" y="593.470736" type="priority"/>
    <node id="cn12" x="1605.320204" y="757.669537" type="priority"/>
    <node id="cn13" x="1733.877726" y="910.878426" type="dead_end"/>
</nodes>
