<?xml version="1.0" encoding="UTF-8"?>
<!-- SUMO's game network "cross" re-timed: the ego's right turn from 1si (link 6) is red
     for the first 45 s, so that the ego arrives on red and waits; then green. Loaded last, this
     program is the one that runs. -->
<additional>
    <tlLogic id="0" type="static" programID="advroad_red_first" offset="0">
        <phase duration="45" state="rrrGGgrrrGGg"/>
        <phase duration="3"  state="rrryygrrryyg"/>
        <phase duration="60" state="GGgrrrGGgrrr"/>
        <phase duration="3"  state="yygrrryygrrr"/>
    </tlLogic>
</additional>
