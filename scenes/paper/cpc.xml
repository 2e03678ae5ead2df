<?xml version="1.0"?>
<!-- CPC, closed-loop positioning control (Zhang et al. 2016, Sec. IV.A, Fig. 3, Table I: mu = 0.12).
     The observer (include/observer.xml) and the simulated robot (include/plant.xml). Protocol:
     - t = 0 to 1.5 s: every cable held at 580 mN (the paper's 0.58 N); the plant settles under
       gravity and those tensions (its top comes to rest near (0, 0, 107) mm); no control;
     - from t = 1.5 s, 8 s of control (the paper's run): every T = 30 ms (period, the paper's
       sampling, about 30 ms) Eq. 18 in force mode, dlambda = -mu W_ea^+ (y - y_d), y the
       motion-capture measurement of the plant's top, the servos driven by Eq. 8;
     - the goal (10, 28.5, -15.5) mm from where the plant's top is measured when control starts
       (EffectorGoal origin="start", the mean over the last 0.63 s of settling, one swing of the
       D experiments' ball: as an experimenter sets a move on the real robot): 34.0 mm like the
       paper's move, toward the north-east cables and down; with the scenes' plant from
       (0.06, 0.30, 106.97) to (10.1, 28.8, 91.5) mm. The paper moves by (+7, +12, +31) mm, mostly
       up; our robot's top moves down as the tensions rise and barely up, so the move is mostly
       sideways. Relative to the start so that a softer or more loaded plant, which rests lower,
       gets the same move: absolute goals leave the workspace of the 30% softer plant. Measured
       on the way: (7, 12, -31), the paper's move mirrored, is beyond the model (its Newton finds
       no equilibrium 0.27 s into the move); at (12, 20, -24) (33.5 mm) every cable carries 2-3 N
       and the closed loop does not settle (last 2 s 0.86 mm).
     Run: build/bin/soro run scenes/paper/cpc.xml --duration 9.5 -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="580"/>
    <Include file="include/observer.xml"/>
    <Include file="include/plant.xml"/>
    <Node name="Control">
        <EffectorGoal name="goal" origin="start" startWindow="0.63" position="10 28.5 -15.5"/>
        <ObserverClosedLoopController name="controller" mu="0.12" mode="force" period="0.03" startTime="1.5"
                                      solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos"/>
        <ControllerMonitor name="monitor" filename="cpc.csv"/>
    </Node>
</Node>
