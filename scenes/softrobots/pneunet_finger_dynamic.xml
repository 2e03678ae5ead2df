<?xml version="1.0"?>
<!-- The SoftRobots PneuNet finger (PneunetGripper tutorial), dynamic: include/pneunet.xml with the
     tutorial's EulerImplicitSolver (rayleighStiffness 0.1, rayleighMass 0.1) at dt = 0.01 s +
     ConstraintSolver, gravity (-9810, 0, 0) mm/s^2, the pressure ramped from 0 to 1.5 kPa over 1 s
     and held; the finger settles to the quasi-static equilibrium of pneunet_finger.xml
     (tests/softrobots).
     Run: build/bin/soro run scenes/softrobots/pneunet_finger_dynamic.xml --duration 3
     Units: mm, kg, s (forces in mN, pressures and Young's moduli in kPa). -->
<Node name="root" gravity="-9810 0 0" dt="0.01">
    <Node name="Finger">
        <Include file="include/pneunet.xml"/>
        <EulerImplicitSolver name="solver" rayleighMass="0.1" rayleighStiffness="0.1"/>
        <ConstraintSolver name="constraints"/>
        <ActuatorSchedule name="ramp" actuator="@/Finger/Cavity/cavity" valueType="force" times="0 1" values="0 1.5"/>
        <ConstraintMonitor name="monitor" filename="pneunet_constraints.jsonl" every="10"/>
    </Node>
</Node>
