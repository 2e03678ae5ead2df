<?xml version="1.0"?>
<!-- The observer of the paper experiments (Zhang et al. 2016, Sec. III; docs/control.md, "The
     paper's experiments"): the FEM model the controller sees, the soro Diamond robot as in
     scenes/diamond/ (diamond.msh: 2687 nodes, corotational, E = 180 kPa, nu = 0.45, 0.5 kg).
     Quasi-static (StaticSolver): one solve per control sample T (the controller's period), which
     supplies W_ea, W_aa, delta_e, delta_a and lambda (Eq. 7-9).
     Choice: the observer has no gravity (gravity="0 0 0"). It models what the cables do to the
     robot, not the robot's weight, which it does not know, like its stiffness and the ball: its
     effector rests 12-13 mm above the real robot's (the plant, plant.xml). The controller corrects
     that with the measurement; the open-loop controller cannot (the paper's OPC, 12.2 mm).
     Solver: Newton on the coupled problem to 0.01 mm (a tenth of the sensor noise), the tangent
     refactored every 5 iterations (newtonRefactorEvery): the corotational tangent is approximate,
     so Newton converges linearly at the high tensions of these runs and a tighter tolerance only
     costs iterations (docs/control.md).
     Cables: one-sided (minForce 0: a cable cannot push), at most 5 N, their tension at the start
     the scene's Value 'initialTension' (mN), at most 3 mm of travel per control sample
     (100 mm/s at T = 30 ms, the servos' speed; a larger step is clamped and flagged saturated)
     and displacement targets of at most cableStroke = 50 mm of shortening (maxPositiveDisp, the
     servos' stroke): the open loop on the 30% softer plant with the ball, whose goal lies 48 mm
     below the model's top, drove the model's cables to 72 mm, where its legs buckle (the tensions
     level off at 3.3 N while the cables shorten) and Newton found no equilibrium. The nominal open
     loops stay below 47 mm; the closed loops' force commands are not bounded by it (up to 67 mm on
     the softer plant, 42 mm nominal). The adaptive scenes (acpc.xml ...) set 80 mm: their model
     knows the weight and takes the servos' own displacements, which on the 30% softer plant reach
     60-72 mm.
     Included by cpc.xml ... otc.xml; units mm, kg, s (mN, kPa). -->
<Node name="Observer" gravity="0 0 0">
    <MeshGmshLoader name="loader" filename="../../diamond/diamond.msh"/>
    <MeshTopology name="topology" src="@loader"/>
    <MechanicalObject name="dofs" src="@loader"/>
    <!-- formulation energy: the constrained quasi-static Newton needs the exact tangent here (on
         SOFA's R K0 R^T it converges linearly, 0.76-0.95 per iteration, and runs out of iterations) -->
    <TetrahedronFEMForceField name="fem" method="large" formulation="energy" youngModulus="180" poissonRatio="0.45"/>
    <UniformMass name="mass" totalMass="0.5"/>
    <BoxROI name="base" box="-16 -16 -41 16 16 46"/>
    <FixedConstraint name="fixed" indices="@base.indices"/>
    <StaticSolver name="solver"/>
    <ConstraintSolver name="constraints" tolerance="0.01" newtonIterations="200" newtonRefactorEvery="5"/>
    <!-- The servos' stroke (mm of shortening), see above; the adaptive scenes set it to 80 mm. -->
    <Value name="cableStroke" value="50"/>
    <Node name="North">
        <MechanicalObject name="points" position="0 90 45"/>
        <CableActuator name="north" pullPoint="0 15 -35" initialForce="@initialTension.value" maxForce="5000" maxPositiveDisp="@cableStroke.value" maxDispVariation="3"/>
        <BarycentricMapping/>
    </Node>
    <Node name="West">
        <MechanicalObject name="points" position="-90 0 45"/>
        <CableActuator name="west" pullPoint="-15 0 -35" initialForce="@initialTension.value" maxForce="5000" maxPositiveDisp="@cableStroke.value" maxDispVariation="3"/>
        <BarycentricMapping/>
    </Node>
    <Node name="South">
        <MechanicalObject name="points" position="0 -90 45"/>
        <CableActuator name="south" pullPoint="0 -15 -35" initialForce="@initialTension.value" maxForce="5000" maxPositiveDisp="@cableStroke.value" maxDispVariation="3"/>
        <BarycentricMapping/>
    </Node>
    <Node name="East">
        <MechanicalObject name="points" position="90 0 45"/>
        <CableActuator name="east" pullPoint="15 0 -35" initialForce="@initialTension.value" maxForce="5000" maxPositiveDisp="@cableStroke.value" maxDispVariation="3"/>
        <BarycentricMapping/>
    </Node>
    <!-- The effector: the top point. Its goal is the controller's (goal link); effectorGoal is
         the rest position, unused. -->
    <Node name="Effector">
        <MechanicalObject name="points" position="0 0 125"/>
        <PositionEffector name="top" effectorGoal="0 0 125"/>
        <BarycentricMapping/>
    </Node>
</Node>
