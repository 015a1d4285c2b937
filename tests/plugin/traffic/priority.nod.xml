<?xml version="1.0" encoding="UTF-8"?>
<!-- A priority junction (SPEC 8.2, minor links), built by netconvert at test time
     (tests/plugin/CMakeLists.txt): a two-way major road west-east through c, and a
     minor road from the south that crosses it to the north and yields (state m). -->
<nodes>
    <node id="w" x="-250" y="0"/>
    <node id="c" x="0" y="0" type="priority"/>
    <node id="e" x="250" y="0"/>
    <node id="s" x="0" y="-200"/>
    <node id="n" x="0" y="200"/>
</nodes>
