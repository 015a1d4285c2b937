<?xml version="1.0" encoding="UTF-8"?>
<!-- A SUMO network cut off in the middle of an element (for tests/reliability). -->
<net version="1.9">
    <edge id="a" from="x" to="y"
