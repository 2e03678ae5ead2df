<?xml version="1.0"?>
<!-- The throughput benchmark of soro sweep (docs/sweeps.md, "Performance"): 16 variants of the
     Diamond cable placement (diamond_cable_placement.xml: the same parameters, ranges, sets and
     metrics), drawn as a Latin hypercube (every sixteenth of each range used once).
     Run: build/bin/soro sweep scenes/sweeps/diamond_cable_placement_latin.xml --jobs 1 (or 2, or
     under mpirun -np 2) -->
<Sweep name="diamond_cable_placement_latin" scene="diamond_design.xml" generator="latin" count="16" seed="2026">
    <Parameter name="height" min="45" max="100"/>
    <Parameter name="radius" min="5" max="35"/>

    <Include file="include/diamond_placement.xml"/>
</Sweep>
