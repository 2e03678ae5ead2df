<?xml version="1.0"?>
<!-- The SoftRobots cable-driven finger (CableGripper tutorial), dynamic: include/finger.xml with
     EulerImplicitSolver at dt = 0.01 s + ConstraintSolver under the tutorial's gravity
     (0, -981, 0) mm/s^2, the cable shortened by 10 mm at 1 mm per sample. Rayleigh damping
     (rayleighMass 0.1, rayleighStiffness 0.1, the values of the SoftRobots tutorials' solvers; the
     reference facts do not give the finger's) so that the finger settles: its settled state is the
     quasi-static equilibrium of finger_static.xml (tests/softrobots).
     Run: build/bin/soro run scenes/softrobots/finger_dynamic.xml --duration 3
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa). -->
<Node name="root" gravity="0 -981 0" dt="0.01">
    <Value name="pull" value="10"/>
    <Node name="Finger">
        <Include file="include/finger.xml"/>
        <EulerImplicitSolver name="solver" rayleighMass="0.1" rayleighStiffness="0.1"/>
        <ConstraintSolver name="constraints"/>
        <ConstraintMonitor name="monitor" filename="finger_constraints.jsonl" every="10"/>
    </Node>
</Node>
