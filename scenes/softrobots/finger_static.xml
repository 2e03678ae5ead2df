<?xml version="1.0"?>
<!-- The SoftRobots cable-driven finger (CableGripper tutorial), quasi-static: include/finger.xml with
     StaticSolver + ConstraintSolver under the tutorial's gravity (0, -981, 0) mm/s^2 (as written
     there: a tenth of the Earth's in these units), the cable shortened by 10 mm (1 mm per sample,
     so 10 samples).
     Run: build/bin/soro run scenes/softrobots/finger_static.xml --samples 15
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa). -->
<Node name="root" gravity="0 -981 0" dt="0.01">
    <Value name="pull" value="10"/>
    <Node name="Finger">
        <Include file="include/finger.xml"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <ConstraintMonitor name="monitor" filename="finger_constraints.jsonl"/>
    </Node>
</Node>
