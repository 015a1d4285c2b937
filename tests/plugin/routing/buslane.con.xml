<?xml version="1.0" encoding="UTF-8"?>
<!-- Both lanes of road_in lead onto the busway: the bus lane straight on, and the
     other lane (for a bus, and for a passenger car whose route breaks there). -->
<connections>
    <connection from="road_in" to="busway" fromLane="0" toLane="0"/>
    <connection from="road_in" to="busway" fromLane="1" toLane="0"/>
</connections>
