<?xml version="1.0"?>
<!-- The soro Diamond robot as a learning environment (soro.Env, docs/python.md "An environment for
     learning"): quasi-static, gravity, four one-sided cables driven by displacement targets (the
     Env's actions) of 0 to 20 mm of shortening (maxPositiveDisp; maxNegativeDisp 0), at most 2 mm
     per sample (maxDispVariation: a larger step is clamped), at most 5 N; the top's goal an
     EffectorGoal 8 mm north of and 13 mm below the top's rest position, around which the Env
     samples an episode's goal (its goal_range). Newton to 0.01 mm and no stability check: a
     learner takes thousands of samples (about 50 ms each with random actions). No output files.
     Mesh and material as diamond_effector.xml. Units: mm, kg, s (mN, kPa).
     Try: PYTHONPATH=build/python python3 -c "import soro; env = soro.Env('scenes/diamond/diamond_env.xml'); print(env.reset(seed=1))" -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Node name="Diamond">
        <MeshGmshLoader name="loader" filename="diamond.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" formulation="energy" youngModulus="180" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.5"/>
        <BoxROI name="base" box="-16 -16 -41 16 16 46"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints" tolerance="0.01" stabilityCheck="none"/>
        <EffectorGoal name="goal" position="0 8 112"/>
        <Node name="North">
            <MechanicalObject name="points" position="0 90 45"/>
            <CableActuator name="north" pullPoint="0 15 -35" maxPositiveDisp="20" maxNegativeDisp="0" maxDispVariation="2" maxForce="5000"/>
            <BarycentricMapping/>
        </Node>
        <Node name="West">
            <MechanicalObject name="points" position="-90 0 45"/>
            <CableActuator name="west" pullPoint="-15 0 -35" maxPositiveDisp="20" maxNegativeDisp="0" maxDispVariation="2" maxForce="5000"/>
            <BarycentricMapping/>
        </Node>
        <Node name="South">
            <MechanicalObject name="points" position="0 -90 45"/>
            <CableActuator name="south" pullPoint="0 -15 -35" maxPositiveDisp="20" maxNegativeDisp="0" maxDispVariation="2" maxForce="5000"/>
            <BarycentricMapping/>
        </Node>
        <Node name="East">
            <MechanicalObject name="points" position="90 0 45"/>
            <CableActuator name="east" pullPoint="15 0 -35" maxPositiveDisp="20" maxNegativeDisp="0" maxDispVariation="2" maxForce="5000"/>
            <BarycentricMapping/>
        </Node>
        <Node name="Effector">
            <MechanicalObject name="points" position="0 0 125"/>
            <PositionEffector name="top" effectorGoal="@../goal.position"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>
