<?xml version="1.0" encoding="UTF-8"?>
<!-- Fixed-time program, 60 s cycle, offset 10 s so that the forecast must use the live phase and not
     assume the cycle starts at t = 0. netconvert numbers the links clockwise from the north:
     link 0 = cross street N -> S, links 1..2 = arterial W -> E (lanes 0, 1).
     Arterial: 30 s green, 4 s yellow, 26 s red (2 s all-red on each side of the cross green). -->
<tlLogics>
    <tlLogic id="J" type="static" programID="0" offset="10">
        <phase duration="30" state="rGG"/>
        <phase duration="4" state="ryy"/>
        <phase duration="2" state="rrr"/>
        <phase duration="20" state="Grr"/>
        <phase duration="2" state="yrr"/>
        <phase duration="2" state="rrr"/>
    </tlLogic>
</tlLogics>
