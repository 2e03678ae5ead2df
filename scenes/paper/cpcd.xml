<?xml version="1.0"?>
<!-- CPCD, closed-loop positioning control with disturbance (Zhang et al. 2016, Sec. IV, Table I: mu = 0.06). The observer (include/observer.xml) and the
     simulated robot (include/plant.xml) as in cpc.xml, which gives the protocol: cables held at the
     initial tension while the plant settles (t < 1.5 s), then control every T = 30 ms.
     Positioning: the goal (10, 28.5, -15.5) mm from the top's measured position when control
     starts (origin="start", 34.0 mm, see cpc.xml); 8 s of control
     (9.5 s in all).
     D: a swinging ball hangs from the plant's top (Disturbance node).
     Run: build/bin/soro run scenes/paper/cpcd.xml --duration 9.5 -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="580"/>
    <Include file="include/observer.xml"/>
    <Include file="include/plant.xml"/>
    <Node name="Control">
        <EffectorGoal name="goal" origin="start" startWindow="0.63" position="10 28.5 -15.5"/>
        <ObserverClosedLoopController name="controller" mu="0.06" mode="force" period="0.03" startTime="1.5"
            solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos"/>
        <ControllerMonitor name="monitor" filename="cpcd.csv"/>
    </Node>
    <!-- The unmodelled disturbance: a 20 g rigid ball on a 100 mm string hanging from the plant's
         top, released 15 degrees from the vertical; the observer knows nothing about it. Its swing
         is damped at 5% of critical (string friction and air drag, lumped: a free swing keeps 73%
         of its amplitude per 0.63 s cycle): the paper's ball stops swaying within its run (Fig. 4:
         the closed-loop error is zero 3.2 s after the start), an undamped pendulum on our plant
         does not (with dampingRatio 0, CPCD's last 2 s are 0.32 mm instead of 0.16). -->
    <Node name="Disturbance">
        <RigidBallDisturbance name="ball" effector="@/Plant/Effector/top" mass="0.02" length="100" initialAngle="15" dampingRatio="0.05"/>
    </Node>
</Node>
