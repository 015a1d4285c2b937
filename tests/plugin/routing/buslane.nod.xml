<?xml version="1.0" encoding="UTF-8"?>
<!-- A straight road with a bus-only stretch (issue #18), built by netconvert at test
     time (tests/plugin/CMakeLists.txt): 200 m of two lanes, the left one a bus lane
     going straight on into 200 m of busway, then 200 m of ordinary road. -->
<nodes>
    <node id="n0" x="0" y="0"/>
    <node id="n1" x="200" y="0" type="priority"/>
    <node id="n2" x="400" y="0" type="priority"/>
    <node id="n3" x="600" y="0"/>
</nodes>
