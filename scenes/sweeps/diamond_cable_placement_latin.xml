<?xml version="1.0"?>
<!-- The throughput benchmark of soro sweep (docs/sweeps.md, "Performance"): 16 variants of the
     Diamond cable placement (diamond_cable_placement.xml: the same parameters, ranges, sets and
     metrics), drawn as a Latin hypercube (every sixteenth of each range used once).
     Run: build/bin/soro sweep scenes/sweeps/diamond_cable_placement_latin.xml --jobs 1 (or 2, or
     under mpirun -np 2) -->
<Sweep name="diamond_cable_placement_latin" scene="diamond_design.xml" generator="latin" count="16" seed="2026">
    <Parameter name="height" min="45" max="100"/>
    <Parameter name="radius" min="5" max="35"/>

    <Set path="Diamond/North/points.position" value="0 {90 * (118 - height) / 73} {height}"/>
    <Set path="Diamond/West/points.position" value="{-90 * (118 - height) / 73} 0 {height}"/>
    <Set path="Diamond/South/points.position" value="0 {-90 * (118 - height) / 73} {height}"/>
    <Set path="Diamond/East/points.position" value="{90 * (118 - height) / 73} 0 {height}"/>
    <Set path="Diamond/North/north.pullPoint" value="0 {radius} -35"/>
    <Set path="Diamond/West/west.pullPoint" value="{-radius} 0 -35"/>
    <Set path="Diamond/South/south.pullPoint" value="0 {-radius} -35"/>
    <Set path="Diamond/East/east.pullPoint" value="{radius} 0 -35"/>

    <Workspace samples="40" nearSingular="0.01"/>
    <Accuracy controller="Diamond/controller" targets="4" samples="30" tolerance="0.1"/>
    <Rank metric="workspace_volume" order="max" top="5"/>
</Sweep>
