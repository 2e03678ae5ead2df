<?xml version="1.0"?>
<!-- The beam of examples/controller_plugin/pi_beam.xml (its comment describes it) driven by the same PI
     controller written in Python (pi_law.py) instead of the C++ plugin: the same gains, the same
     samples (a test compares the two runs' control.csv byte for byte).
     Run: build/bin/soro run examples/python/pi_beam.xml --samples 60 -->
<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <GridMesh name="grid" min="0 0 0" max="100 10 10" n="10 2 2"/>
        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <TetrahedronFEMForceField name="fem" method="small" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint name="fixed" indices="@clamp.indices"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints" tolerance="1e-12"/>
        <EffectorGoal name="goal" position="98.94 4.45 5.78"/>
        <PythonController name="controller" file="pi_law.py" class="PI" parameters="kp=0.5 ki=10" goal="@goal"/>
        <ControllerMonitor name="monitor" filename="control.csv"/>
        <Node name="A">
            <MechanicalObject name="points" position="50 5 9  99 5 9"/>
            <CableActuator name="a" pullPoint="-10 5 9"/>
            <BarycentricMapping/>
        </Node>
        <Node name="B">
            <MechanicalObject name="points" position="50 1.5358984 3  99 1.5358984 3"/>
            <CableActuator name="b" pullPoint="-10 1.5358984 3"/>
            <BarycentricMapping/>
        </Node>
        <Node name="C">
            <MechanicalObject name="points" position="50 8.4641016 3  99 8.4641016 3"/>
            <CableActuator name="c" pullPoint="-10 8.4641016 3"/>
            <BarycentricMapping/>
        </Node>
        <Node name="Tip">
            <MechanicalObject name="points" position="100 5 5"/>
            <PositionEffector name="tip" effectorGoal="@../goal.position"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>
