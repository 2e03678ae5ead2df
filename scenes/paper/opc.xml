<?xml version="1.0"?>
<!-- OPC, open-loop positioning control (Zhang et al. 2016, Sec. IV, Table I: mu = 0.5). The observer (include/observer.xml) and the
     simulated robot (include/plant.xml) as in cpc.xml, which gives the protocol: cables held at the
     initial tension while the plant settles (t < 1.5 s), then control every T = 30 ms.
     Positioning: the goal (10, 28.5, -15.5) mm from the top's measured position when control
     starts (origin="start", 34.0 mm, see cpc.xml); 8 s of control
     (9.5 s in all).
     Open loop (the paper's footnote 4): the same law with y from the observer model, not the
     measurement; the model reaches the goal, the robot does not (model mismatch, gravity).
     Open loop uses the displacement form of the law (Eq. 23, ddelta_a = -mu J^+ (y - y_d), the
     same law on the model, Sec. IV): at mu = 0.5 the first force step (half of the 34 mm move in
     one sample) is beyond what the observer's quasi-static Newton solves in one sample, while
     displacement targets are rate-limited by the cables' maxDispVariation (3 mm per sample).
     Run: build/bin/soro run scenes/paper/opc.xml --duration 9.5 -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="580"/>
    <Include file="include/observer.xml"/>
    <Include file="include/plant.xml"/>
    <Node name="Control">
        <EffectorGoal name="goal" origin="start" startWindow="0.63" position="10 28.5 -15.5"/>
        <OpenLoopController name="controller" mu="0.5" mode="displacement" period="0.03" startTime="1.5"
            solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos"/>
        <ControllerMonitor name="monitor" filename="opc.csv"/>
    </Node>
</Node>
