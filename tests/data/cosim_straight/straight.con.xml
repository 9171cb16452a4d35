<?xml version="1.0" encoding="UTF-8"?>
<!-- Through movements only: two arterial lanes straight on, the cross street straight on. -->
<connections>
    <connection from="WJ" to="JE" fromLane="0" toLane="0"/>
    <connection from="WJ" to="JE" fromLane="1" toLane="1"/>
    <connection from="NJ" to="JS" fromLane="0" toLane="0"/>
</connections>
