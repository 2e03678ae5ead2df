<?xml version="1.0"?>
<!-- The base scene of the Diamond cable-placement sweep (diamond_cable_placement.xml, docs/sweeps.md):
     the soro Diamond robot (scenes/diamond/diamond.msh, 2687 nodes, corotational, E = 180 kPa,
     nu = 0.45, 0.5 kg) quasi-static, four one-sided cables and the top effector, as the observer
     of the paper experiments (scenes/paper/include/observer.xml), without gravity like it: the
     sweep compares what the cables do to the robot (and the robot's full weight at once, from the
     undeformed mesh, is a load the quasi-static Newton solve does not converge under in one
     sample). Plus what the design metrics need:
     - every cable's shortening limited to 0..12 mm (maxPositiveDisp: the workspace samples draw
       the shortenings in that range), at most 5 N of tension, and at most 3 mm of change per
       sample (maxDispVariation: larger steps of several cables at once can make the
       corotational Newton solve diverge; the workspace samples walk to each draw in such steps);
     - a closed-loop controller on the model itself (no sensor: the ideal plant), Eq. 23 in
       displacement mode with mu = 0.8, whose goal the sweep sets at run time (the accuracy
       metric); the EffectorGoal is its goal when the scene is run on its own.
     The cables run from the knees (0, +-90, 45), (+-90, 0, 45) to pull points 15 mm from the
     axis, 35 mm below the base's centre: the nominal design the sweep varies.
     Run on its own: build/bin/soro run scenes/sweeps/diamond_design.xml --samples 20 -->
<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Diamond">
        <MeshGmshLoader name="loader" filename="../diamond/diamond.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="180" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.5"/>
        <BoxROI name="base" box="-16 -16 -41 16 16 46"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints" tolerance="0.01" newtonIterations="200" newtonRefactorEvery="5"/>
        <Node name="North">
            <MechanicalObject name="points" position="0 90 45"/>
            <CableActuator name="north" pullPoint="0 15 -35" maxForce="5000" maxPositiveDisp="12" maxDispVariation="3"/>
            <BarycentricMapping/>
        </Node>
        <Node name="West">
            <MechanicalObject name="points" position="-90 0 45"/>
            <CableActuator name="west" pullPoint="-15 0 -35" maxForce="5000" maxPositiveDisp="12" maxDispVariation="3"/>
            <BarycentricMapping/>
        </Node>
        <Node name="South">
            <MechanicalObject name="points" position="0 -90 45"/>
            <CableActuator name="south" pullPoint="0 -15 -35" maxForce="5000" maxPositiveDisp="12" maxDispVariation="3"/>
            <BarycentricMapping/>
        </Node>
        <Node name="East">
            <MechanicalObject name="points" position="90 0 45"/>
            <CableActuator name="east" pullPoint="15 0 -35" maxForce="5000" maxPositiveDisp="12" maxDispVariation="3"/>
            <BarycentricMapping/>
        </Node>
        <Node name="Effector">
            <MechanicalObject name="points" position="0 0 125"/>
            <PositionEffector name="top" effectorGoal="0 0 125"/>
            <BarycentricMapping/>
        </Node>
        <EffectorGoal name="goal" position="0 10 110"/>
        <ObserverClosedLoopController name="controller" mu="0.8" mode="displacement" goal="@goal"/>
    </Node>
</Node>
