<?xml version="1.0"?>
<!-- The CPC experiment of scenes/paper/cpc.xml (its comment gives the protocol) with the control law
     written in Python: Eq. 18 in cpc_law.py, run by a PythonController in place of the
     ObserverClosedLoopController, with the same mu, period, start, goal, sensor and plant.
     Run: build/bin/soro run examples/python/cpc.xml --duration 9.5
     or from Python: examples/python/cpc.py (which also compares it with the C++ controller). -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Value name="initialTension" value="580"/>
    <Include file="../../scenes/paper/include/observer.xml"/>
    <Include file="../../scenes/paper/include/plant.xml"/>
    <Node name="Control">
        <EffectorGoal name="goal" origin="start" startWindow="0.63" position="10 28.5 -15.5"/>
        <PythonController name="controller" file="cpc_law.py" class="CPC" parameters="mu=0.12" period="0.03" startTime="1.5"
                          solver="@/Observer/constraints" goal="@goal" sensor="@/Plant/mocap" plant="@/Plant/servos"/>
        <ControllerMonitor name="monitor" filename="cpc.csv"/>
    </Node>
</Node>
