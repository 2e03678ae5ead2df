<?xml version="1.0"?>
<!-- The attribute values and metrics of the Diamond cable-placement sweeps (diamond_cable_placement.xml,
     diamond_cable_placement_latin.xml), from their parameters height and radius (docs/sweeps.md):
     each cable attached at height h on the centre line of its leg's upper beam, 90 (118 - h) / 73 mm
     from the axis, and pulled from r mm off the axis, 35 mm below the base's centre; all four legs
     alike. Metrics: rest, 40 workspace samples, the closed loop to 4 targets of the nominal
     workspace (30 control samples each, 0.1 mm). -->
<Group>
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
</Group>
