<?xml version="1.0" encoding="UTF-8"?>
<!-- Demand for the cosim integration test: the ego's route and type, and one leader that departs at
     t = 0 and cruises at 8 m/s (below the limit), so an ego inserted a few seconds later catches up
     with it within the sensing range. -->
<routes>
    <vType id="ego" accel="2.6" decel="4.5" sigma="0" length="4.8" minGap="2.5" maxSpeed="40" carFollowModel="IDM"/>
    <vType id="bg" accel="2.6" decel="4.5" sigma="0" length="5.0" minGap="2.5" maxSpeed="8" speedDev="0"/>
    <route id="ego_route" edges="WJ JE"/>
    <vehicle id="lead" type="bg" route="ego_route" depart="0" departSpeed="8" departLane="0"/>
</routes>
