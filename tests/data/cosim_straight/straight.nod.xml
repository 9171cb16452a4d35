<?xml version="1.0" encoding="UTF-8"?>
<!-- Tiny test corridor for the cosim integration test: a 1 km straight road W -> E with one fixed-time
     signal at x = 500 m (node J), flat before it and a +2 % grade after it (z rises 10 m over ~490 m).
     A one-way cross street N -> S (no traffic) gives the junction a real size, so the ego's route has
     an internal junction lane of some metres that the distance coordinate must include. -->
<nodes>
    <node id="W" x="0.0" y="0.0" z="0.0" type="priority"/>
    <node id="J" x="500.0" y="0.0" z="0.0" type="traffic_light" tl="J"/>
    <node id="E" x="1000.0" y="0.0" z="10.0" type="priority"/>
    <node id="N" x="500.0" y="200.0" z="0.0" type="priority"/>
    <node id="S" x="500.0" y="-200.0" z="0.0" type="priority"/>
</nodes>
