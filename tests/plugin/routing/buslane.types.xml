<?xml version="1.0" encoding="UTF-8"?>
<!-- vTypes for ego.type: one the size of config/vehicle.yaml's car, one of a bus's size. -->
<routes>
    <vType id="ego_bus" vClass="bus" length="4.52" width="1.817"/>
    <vType id="city_bus" vClass="bus" length="12.0" width="2.55"/>
</routes>
