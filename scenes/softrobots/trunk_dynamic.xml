<?xml version="1.0"?>
<!-- The SoftRobots Trunk, dynamic, with the tutorial's solvers: include/trunk.xml (mesh, material,
     base, eight cables, tip effector) with EulerImplicitSolver (rayleighMass 0.1, rayleighStiffness
     0.1: SOFA's linearized implicit Euler) at dt = 0.01 s + ConstraintSolver, under gravity
     (0, -9810, 0) mm/s^2 across the trunk, so that it droops and swings down, then settles.
     Commands: cable L0 shortened by 20 mm (1 mm per sample), the other cables held at their rest
     length (displacement 0, one-sided: a cable that would have to push goes slack); other commands
     with --set, e.g. --set pullL0.value=0 --set pullS2.value=30 --set pullL1.value=10.
     Held by its cables, the drooping trunk buckles sideways: it settles about 11 mm off the plane
     x = 0 (SOFA's runs: 10-26 mm; tests/softrobots), where trunk_static.xml ends too.
     Run: build/bin/soro run scenes/softrobots/trunk_dynamic.xml --duration 10
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa). -->
<Node name="root" gravity="0 -9810 0" dt="0.01">
    <Value name="pullL0" value="20"/>
    <Value name="pullL1" value="0"/>
    <Value name="pullL2" value="0"/>
    <Value name="pullL3" value="0"/>
    <Value name="pullS0" value="0"/>
    <Value name="pullS1" value="0"/>
    <Value name="pullS2" value="0"/>
    <Value name="pullS3" value="0"/>
    <Node name="Trunk">
        <Include file="include/trunk.xml"/>
        <EulerImplicitSolver name="solver" rayleighMass="0.1" rayleighStiffness="0.1"/>
        <ConstraintSolver name="constraints"/>
        <ConstraintMonitor name="monitor" filename="trunk_constraints.jsonl" every="10"/>
    </Node>
</Node>
