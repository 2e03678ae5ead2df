<?xml version="1.0"?>
<!-- Open-loop positioning of the PneuNet fingertip (the seed paper's OPC, Eq. 18, with a pressure
     actuator): the observer is the quasi-static finger of include/pneunet.xml; the "real" finger
     (the plant) is the same finger carrying an unmodelled payload of 30 mN (3 g) on its tip's
     nodes (it lowers the tip by 1.9 mm at rest), its cavity fed by a volume-controlled pump (ServoCablePlant: the controller's commands
     become volume-growth targets by Eq. 8, at most 200 mm3 per sample), its tip measured with 0.05 mm
     noise. From t = 0.1 s, every 10 ms, dp = -mu W_ea^+ (y - y_d) with y the measured tip height
     and y_d 4 mm above the tip's rest height; pneunet_opc.xml is the same move in open loop (y
     from the observer), which the payload makes miss. tests/control/test_pressure_control.cpp
     compares the two.
     Run: build/bin/soro run scenes/softrobots/pneunet_cpc.xml --duration 2
     Units: mm, kg, s (forces in mN, pressures and Young's moduli in kPa). -->
<Node name="root" gravity="-9810 0 0" dt="0.01">
    <Node name="Observer">
        <Include file="include/pneunet.xml"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
    </Node>
    <Node name="Plant">
        <Include file="include/pneunet.xml"/>
        <BoxROI name="tipBox" box="-116 14 -11 -110 31 11"/>
        <ConstantForceField name="payload" indices="@tipBox.indices" totalForce="0 -30 0"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <ServoCablePlant name="pump"/>
        <MotionCaptureSensor name="sensor" sigma="0.05" seed="19"/>
    </Node>
    <Node name="Control">
        <EffectorGoal name="goal" position="-113 29 0"/>
        <OpenLoopController name="controller" mu="0.5" mode="force" startTime="0.1"
                                      solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/sensor" plant="@/Plant/pump"/>
        <ControllerMonitor name="monitor" filename="pneunet_opc.csv"/>
    </Node>
</Node>
