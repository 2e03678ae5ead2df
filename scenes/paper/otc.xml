<?xml version="1.0"?>
<!-- OTC, open-loop tracking control (Zhang et al. 2016, Sec. IV, Table I: mu = 0.5). The observer (include/observer.xml) and the
     simulated robot (include/plant.xml) as in cpc.xml, which gives the protocol: cables held at the
     initial tension while the plant settles (t < 1.5 s), then control every T = 30 ms.
     Tracking as ctc.xml (870 mN, the 20 mm circle 4 mm below the start, one period), open loop.
     Open loop uses the displacement form of the law (Eq. 23, ddelta_a = -mu J^+ (y - y_d), the
     same law on the model, Sec. IV): at mu = 0.5 the first force step (half of the 29 mm move in
     one sample) is beyond what the observer's quasi-static Newton solves in one sample, while
     displacement targets are rate-limited by the cables' maxDispVariation (3 mm per sample).
     Run: build/bin/soro run scenes/paper/otc.xml --duration 32.92 -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="870"/>
    <Include file="include/observer.xml"/>
    <Include file="include/plant.xml"/>
    <Node name="Control">
        <CircleTrajectory name="goal" origin="start" startWindow="0.63" center="0 0 -4" radius="20" period="31.41592653589793" plane="yx" phase="-0.3"/>
        <OpenLoopController name="controller" mu="0.5" mode="displacement" period="0.03" startTime="1.5"
            solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos"/>
        <ControllerMonitor name="monitor" filename="otc.csv"/>
    </Node>
</Node>
