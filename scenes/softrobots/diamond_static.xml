<?xml version="1.0"?>
<!-- The SoftRobots Diamond, quasi-static: include/diamond.xml with StaticSolver + ConstraintSolver
     under gravity (0, 0, -9810) mm/s^2: the north cable shortened by 20 mm (1 mm per sample, so
     20 samples), the others held at their length, as in SOFA's reference scene
     (../shared/data/sofa-diamond-reference/diamond_euler_out.scn; SOFA's equilibrium effector
     (0.202087, -15.1829, 126.696) mm, cable forces (3345.5, -415.4, 2478.0, -375.1) mN;
     tests/softrobots compares).
     Run: build/bin/soro run scenes/softrobots/diamond_static.xml --samples 25
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); lambda is a force (SOFA
     reports the impulse lambda dt). -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="pullNorth" value="20"/>
    <Value name="pullWest" value="0"/>
    <Value name="pullSouth" value="0"/>
    <Value name="pullEast" value="0"/>
    <Value name="maxDispVariation" value="1"/>
    <Node name="Diamond">
        <Include file="include/diamond.xml"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <ConstraintMonitor name="monitor" filename="diamond_constraints.jsonl"/>
    </Node>
</Node>
