<?xml version="1.0"?>
<!-- The SoftRobots PneuNet finger (PneunetGripper tutorial), quasi-static: include/pneunet.xml with
     StaticSolver + ConstraintSolver under the tutorial's gravity (-9810, 0, 0) mm/s^2, the cavity's
     pressure ramped from 0 to 1.5 kPa over 1 s (100 samples of 10 ms) and held. Output, per sample: the
     pressure, the cavity's volume and its growth, and the fingertip's position
     (pneunet_constraints.jsonl: actuators.cavity.lambda (kPa), .length (the volume, mm3), .delta
     (its growth, mm3), effectors.tip).
     Run: build/bin/soro run scenes/softrobots/pneunet_finger.xml --samples 101
     Units: mm, kg, s (forces in mN, pressures and Young's moduli in kPa). -->
<Node name="root" gravity="-9810 0 0" dt="0.01">
    <Node name="Finger">
        <Include file="include/pneunet.xml"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <ActuatorSchedule name="ramp" actuator="@/Finger/Cavity/cavity" valueType="force" times="0 1" values="0 1.5"/>
        <ConstraintMonitor name="monitor" filename="pneunet_constraints.jsonl"/>
    </Node>
</Node>
