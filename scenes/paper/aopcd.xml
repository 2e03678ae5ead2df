<?xml version="1.0"?>
<!-- AOPCD, open-loop positioning control with disturbance on the adaptive observer (soro's extension of the seed paper: its future work). opcd.xml with the controller's
     model corrected from the measurements while it controls (AdaptiveObserver, below); everything
     else as in opcd.xml: the observer, the plant, the protocol, the gain and the goal.
     The monitor adds each parameter's estimate, its standard deviation and flags per sample.
     Run: build/bin/soro run scenes/paper/aopcd.xml --duration 9.5 -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="580"/>
    <Include file="include/observer.xml"/>
    <Include file="include/plant.xml"/>
    <!-- The model and the servos share the cables' zero (calibrate "false"), and its cables get the
         servos' travel (80 mm): docs/control.md, "The cables' zero". -->
    <Set path="Plant/servos.calibrate" value="false"/>
    <Set path="Observer/cableStroke.value" value="80"/>
    <Node name="Control">
        <EffectorGoal name="goal" origin="start" startWindow="0.63" position="10 28.5 -15.5"/>
        <OpenLoopController name="controller" mu="0.5" mode="displacement" period="0.03" startTime="1.5"
            solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos" estimator="@adapt"/>
        <!-- The adaptive observer (docs/control.md, "The adaptive observer"): the model knows the
             robot's weight (gravity on its 0.5 kg, which the paper's observer leaves out) and
             estimates its stiffness scale (E = s 180 kPa) and a constant load on the top (an
             unmodelled weight: the ball, the finer plant's extra sag) from the measurements, at
             every control sample, by recursive least squares on the model's sensitivities. -->
        <AdaptiveObserver name="adapt" solver="@/Observer/constraints" gravity="0 0 -9810" stiffness="/Observer/fem"/>
        <ControllerMonitor name="monitor" filename="aopcd.csv"/>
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
