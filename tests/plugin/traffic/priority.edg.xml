<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="major_we" from="w" to="c" priority="3" numLanes="1" speed="13.89"/>
    <edge id="major_we_out" from="c" to="e" priority="3" numLanes="1" speed="13.89"/>
    <edge id="major_ew" from="e" to="c" priority="3" numLanes="1" speed="13.89"/>
    <edge id="major_ew_out" from="c" to="w" priority="3" numLanes="1" speed="13.89"/>
    <edge id="minor_in" from="s" to="c" priority="1" numLanes="1" speed="13.89"/>
    <edge id="minor_out" from="c" to="n" priority="1" numLanes="1" speed="13.89"/>
</edges>
