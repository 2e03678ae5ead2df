<?xml version="1.0"?>
<!-- CTC, closed-loop tracking control (Zhang et al. 2016, Sec. IV, Table I: mu = 0.12). The observer (include/observer.xml) and the
     simulated robot (include/plant.xml) as in cpc.xml, which gives the protocol: cables held at the
     initial tension while the plant settles (t < 1.5 s), then control every T = 30 ms.
     Tracking: start at 870 mN per cable (the paper's 0.87 N); follow a 20 mm circle in a
     horizontal plane with period 2 pi 5 s (the paper's [2 + 20 sin(t/5), -122 + 20 cos(t/5),
     150] mm), centred 4 mm below where the plant's top is measured when control starts
     (CircleTrajectory origin="start", as the positioning goals: a softer plant rests lower and
     gets the same circle about its rest; with the scenes' plant the centre is (0, 0, 99.7)):
     p = start + (0, 0, -4) + 20 (cos th y + sin th x), th = (t - 1.5 s) / 5 s, so the circle
     starts on +y when control starts; one period of control (32.92 s in all).
     Run: build/bin/soro run scenes/paper/ctc.xml --duration 32.92 -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="870"/>
    <Include file="include/observer.xml"/>
    <Include file="include/plant.xml"/>
    <Node name="Control">
        <CircleTrajectory name="goal" origin="start" startWindow="0.63" center="0 0 -4" radius="20" period="31.41592653589793" plane="yx" phase="-0.3"/>
        <ObserverClosedLoopController name="controller" mu="0.12" mode="force" period="0.03" startTime="1.5"
            solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos"/>
        <ControllerMonitor name="monitor" filename="ctc.csv"/>
    </Node>
</Node>
