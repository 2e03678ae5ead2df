<?xml version="1.0"?>
<!-- Where to attach and where to pull the Diamond robot's cables (docs/sweeps.md): 8 x 7 = 56
     variants of scenes/sweeps/diamond_design.xml, on a grid of
     - height: where each cable is attached along the upper beam of its leg, from the knee
       (45 mm) up to 100 mm (the beam's centre line runs from the knee (90, 45) to (0, 118) in
       each leg's vertical plane: at height h the point is 90 (118 - h) / 73 mm from the axis);
     - radius: how far from the axis the cables are pulled, 5 to 35 mm, 35 mm below the base's
       centre (pull points at (0, +-r, -35), (+-r, 0, -35)).
     All four legs change together (the robot stays symmetric). Metrics: at rest, the workspace of
     40 seeded cable shortenings (0..12 mm each), the closed loop to 4 targets of the nominal
     workspace (the base scene: height 45, radius 15).
     Run: build/bin/soro sweep scenes/sweeps/diamond_cable_placement.xml --jobs 2 -->
<Sweep name="diamond_cable_placement" scene="diamond_design.xml" generator="grid" seed="2026">
    <Parameter name="height" min="45" max="100" count="8"/>
    <Parameter name="radius" min="5" max="35" count="7"/>

    <Include file="include/diamond_placement.xml"/>
</Sweep>
