<?xml version="1.0" encoding="UTF-8"?>
<!-- city-signal.net.xml's light at the side-road junction kn3 re-timed: the ego's straight
     link (k2 to k3, link 5) is red for the first 45 s, so that the ego comes to it on red
     and waits; then green for 42 s, and so on. Loaded after the net, it is the program
     that runs. -->
<additional>
    <tlLogic id="kn3" type="static" programID="advroad_red_first" offset="0">
        <phase duration="45" state="rrGGGr"/>
        <phase duration="3"  state="rryyyr"/>
        <phase duration="42" state="GgrrGG"/>
        <phase duration="3"  state="yyrryy"/>
    </tlLogic>
</additional>
