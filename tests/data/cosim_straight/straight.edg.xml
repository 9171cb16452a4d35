<?xml version="1.0" encoding="UTF-8"?>
<!-- Two lanes on the arterial (so the route has a lane choice) and one on the cross street. Speed limits
     differ (50 km/h, 70 km/h) so the route geometry test can see the change at the signal. -->
<edges>
    <edge id="WJ" from="W" to="J" numLanes="2" speed="13.89"/>
    <edge id="JE" from="J" to="E" numLanes="2" speed="19.44"/>
    <edge id="NJ" from="N" to="J" numLanes="1" speed="13.89"/>
    <edge id="JS" from="J" to="S" numLanes="1" speed="13.89"/>
</edges>
