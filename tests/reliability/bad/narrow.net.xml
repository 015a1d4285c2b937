<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15 03:47:03 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="narrow.nod.xml"/>
        <edge-files value="narrow.edg.xml"/>
    </input>

    <output>
        <output-file value="narrow.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,200.00,0.00" origBoundary="0.00,0.00,200.00,0.00" projParameter="!"/>

    <edge id="narrow" from="a" to="b" priority="-1">
        <lane id="narrow_0" index="0" speed="13.89" length="200.00" width="1.50" shape="0.00,-0.75 200.00,-0.75"/>
    </edge>

    <junction id="a" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-1.50"/>
    <junction id="b" type="dead_end" x="200.00" y="0.00" incLanes="narrow_0" intLanes="" shape="200.00,-1.50 200.00,0.00"/>

</net>
