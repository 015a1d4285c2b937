<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="road_in" from="n0" to="n1" numLanes="2" speed="13.89">
        <lane index="1" allow="bus"/>
    </edge>
    <edge id="busway" from="n1" to="n2" numLanes="1" speed="13.89" allow="bus"/>
    <edge id="road_out" from="n2" to="n3" numLanes="1" speed="13.89"/>
</edges>
