<?xml version="1.0"?>
<!-- The SoftRobots Diamond, dynamic, with SOFA's reference set-up
     (../shared/data/sofa-diamond-reference/diamond_euler_out.scn): include/diamond.xml with
     EulerImplicitSolver (SOFA's defaults: no Rayleigh damping; one linearized implicit step per
     sample) at dt = 0.1 s + ConstraintSolver, gravity (0, 0, -9810) mm/s^2, the north cable
     shortened by 20 mm from the first step, the others held at their length. SOFA settles by step
     ~50 (5 s) at the effector (0.202087, -15.1829, 126.696) mm; its step-1 W is dt H (M + dt^2 K)^-1 H^T
     (soro's W_aa times dt). tests/softrobots compares.
     Run: build/bin/soro run scenes/softrobots/diamond_dynamic.xml --duration 20
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); lambda is a force (SOFA
     reports the impulse lambda dt). -->
<Node name="root" gravity="0 0 -9810" dt="0.1">
    <Value name="pullNorth" value="20"/>
    <Value name="pullWest" value="0"/>
    <Value name="pullSouth" value="0"/>
    <Value name="pullEast" value="0"/>
    <Value name="maxDispVariation" value="1e9"/>
    <Node name="Diamond">
        <Include file="include/diamond.xml"/>
        <EulerImplicitSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <ConstraintMonitor name="monitor" filename="diamond_constraints.jsonl" every="10"/>
    </Node>
</Node>
