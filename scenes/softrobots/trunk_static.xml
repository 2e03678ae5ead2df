<?xml version="1.0"?>
<!-- The SoftRobots Trunk, quasi-static: include/trunk.xml (mesh, material, base, eight cables, tip
     effector) with StaticSolver + ConstraintSolver, under gravity (0, -9810, 0) mm/s^2 across the
     trunk, so that it droops. Commands: cable L0 shortened by 20 mm (1 mm per sample), the other
     cables held at their rest length (displacement 0, one-sided: a cable that would have to push
     goes slack); other commands with --set, e.g. --set pullL0.value=0 --set pullS2.value=30
     --set pullL1.value=10.
     SOFA's "large" force has no symmetric tangent and the held cables compress the trunk (the
     corotated energy's Hessian is indefinite there): the constrained Newton then solves with the
     exact Jacobian by GMRES (constraint/CoupledNewton.h). The first sample walks the whole
     gravity load from rest (about 20 s on one core), the others take 15-20 iterations. The L0
     pull ends at the equilibrium the dynamic variant settles in, off the plane x = 0, and the
     stability check finds it stable (tests/softrobots/test_trunk_static.cpp).
     Run: build/bin/soro run scenes/softrobots/trunk_static.xml --samples 21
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
        <ConstraintMonitor name="monitor" filename="trunk_static_constraints.jsonl" every="10"/>
    </Node>
</Node>
