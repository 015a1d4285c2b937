<?xml version="1.0" encoding="UTF-8"?>
<!-- SUMO's game network "cross" re-timed: the ego's right turn from 1si (link 6) is green for the
     first 27 s, then yellow for 3 s, then red. On the free road the ego (dd-envelope at 2 s) is then
     about 10 m before the stop line at 7.4 m/s, where stopping would need about 21 m at the braking
     a light may ask of it: too late to stop, so it goes through on yellow (about 1.6 s later). -->
<additional>
    <tlLogic id="0" type="static" programID="advroad_yellow_late" offset="0">
        <phase duration="27" state="GGgrrrGGgrrr"/>
        <phase duration="3"  state="yygrrryygrrr"/>
        <phase duration="60" state="rrrGGgrrrGGg"/>
        <phase duration="3"  state="rrryygrrryyg"/>
    </tlLogic>
</additional>
