<?xml version="1.0"?>
<!-- CPC, closed-loop positioning control (Zhang et al. 2016, Sec. IV.A, Fig. 3, Table I: mu = 0.12).
     The observer (include/observer.xml) and the simulated robot (include/plant.xml). Protocol:
     - t = 0 to 1.5 s: every cable held at 580 mN (the paper's 0.58 N); the plant settles under
       gravity and those tensions (its top comes to rest near (0, 0, 107) mm); no control;
     - from t = 1.5 s, 8 s of control (the paper's run): every T = 30 ms (period, the paper's
       sampling, about 30 ms) Eq. 18 in force mode, dlambda = -mu W_ea^+ (y - y_d), y the
       motion-capture measurement of the plant's top, the servos driven by Eq. 8;
     - the goal (5, 15, -15) mm from where the plant's top is measured when control starts
       (EffectorGoal origin="start", as an experimenter sets a move on the real robot): 21.6 mm,
       down and toward the north-east cables; with the scenes' plant it is (5, 15, 92) mm. Relative
       to the start so that a softer or heavier-loaded plant, which rests lower, gets the same move:
       the absolute (5, 15, 92) is outside the workspace of the 30% softer plant with the ball
       (cpcd.xml) and on the circle (ctc.xml). The paper moves by (+7, +12, +31) mm, 34 mm, mostly
       up; our robot's top moves down as the tensions rise and barely up, and farther moves fail
       for reasons of our robot, measured: at (6, 18, -22) (28.8 mm) every cable carries 2-3 N and
       the plant swings by +-1 mm in x (about 1.4 s per cycle) under the closed loop (last 2 s
       0.74 mm); at (10, 30, -12) (33.5 mm) two cables go slack (the edge of the workspace, 242
       saturated samples).
     Run: build/bin/soro run scenes/paper/cpc.xml --duration 9.5 -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="580"/>
    <Include file="include/observer.xml"/>
    <Include file="include/plant.xml"/>
    <Node name="Control">
        <EffectorGoal name="goal" origin="start" startWindow="0.63" position="5 15 -15"/>
        <ObserverClosedLoopController name="controller" mu="0.12" mode="force" period="0.03" startTime="1.5"
                                      solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos"/>
        <ControllerMonitor name="monitor" filename="cpc.csv"/>
    </Node>
</Node>
