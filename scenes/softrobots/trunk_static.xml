<?xml version="1.0"?>
<!-- The SoftRobots Trunk, quasi-static: include/trunk.xml (mesh, material, base, eight cables,
     tip effector) with StaticSolver + ConstraintSolver, under gravity (0, -9810, 0) mm/s^2 across
     the trunk, so that it droops (a linear solve would put the tip 630 mm down for a 195 mm trunk:
     the equilibrium is a large rotation, solved by continuation, docs/solvers.md).
     Commands: cable L0 shortened by 20 mm (at most 1 mm per sample: 20 samples to get there), the
     other cables held at their rest length (displacement 0, one-sided: a cable that would have to
     push goes slack). Other commands with --set, e.g. S2 at 30 mm with L1 at 10 mm:
       soro run scenes/softrobots/trunk_static.xml --samples 40 --set pullL0.value=0 --set pullS2.value=30 --set pullL1.value=10
     The drooping trunk held by its cables can be unstable to sideways buckling (SOFA's dynamic runs
     settle 10-26 mm off the plane of symmetry); a quasi-static equilibrium whose tangent is not
     positive definite is reported as unstable in the run's output (docs/solvers.md).
     Run: build/bin/soro run scenes/softrobots/trunk_static.xml --samples 25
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
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <ConstraintMonitor name="monitor" filename="trunk_constraints.jsonl"/>
    </Node>
</Node>
