<?xml version="1.0"?>
<!-- The simulated real robot of the paper experiments (design.md, "The real robot";
     docs/control.md): a second Diamond the controller cannot see. What differs from the observer
     (observer.xml), on purpose:
     - a finer mesh of the same geometry: diamond_fine.msh, 6310 nodes (diamond.geo with h = 4.5:
       gmsh -3 -format msh22 diamond.geo -setnumber h 4.5 -o diamond_fine.msh);
     - other constants: E = 207 kPa (15% stiffer), nu = 0.42;
     - gravity (the root's, -9810 mm/s^2 along z) and dynamics: backward Euler at the scene's dt
       (10 ms, three steps per control sample of 30 ms) with Rayleigh damping (2 1/s on M, 0.02 s
       on K; on this exact tangent, indefinite where the cables compress the legs, the damping
       puts energy in and the top swings under constant servo targets: docs/solvers.md, "Damping
       on the exact tangent"; dampingStiffness="positive" stops it, not yet taken here because it
       moves the figures of docs/control.md, which are to be remeasured with it); the operator
       is refactored every 10 steps or when a node moved 0.5 mm since (ConstraintSolver
       refactorEvery / refactorDisplacement);
     - servo-driven cables (ServoCablePlant): the controller's commands are displacement targets,
       followed at most 1 mm per step (100 mm/s); before control starts the cables hold the
       scene's initialTension by force, and the servos take that position as their zero
       (calibrate="true");
     - a motion-capture sensor on the top: 0.1 mm Gaussian noise per axis, seeded.
     Included by cpc.xml ... otc.xml; the D experiments hang a RigidBallDisturbance from
     /Plant/Effector/top. Units mm, kg, s (mN, kPa). -->
<Node name="Plant">
    <MeshGmshLoader name="loader" filename="../../diamond/diamond_fine.msh"/>
    <MeshTopology name="topology" src="@loader"/>
    <MechanicalObject name="dofs" src="@loader"/>
    <!-- formulation energy: the constrained quasi-static Newton needs the exact tangent here (on
         SOFA's R K0 R^T it converges linearly, 0.76-0.95 per iteration, and runs out of iterations) -->
    <TetrahedronFEMForceField name="fem" method="large" formulation="energy" youngModulus="207" poissonRatio="0.42"/>
    <UniformMass name="mass" totalMass="0.5"/>
    <BoxROI name="base" box="-16 -16 -41 16 16 46"/>
    <FixedConstraint name="fixed" indices="@base.indices"/>
    <EulerImplicitSolver name="solver" rayleighMass="2" rayleighStiffness="0.02"/>
    <ConstraintSolver name="constraints" refactorEvery="10" refactorDisplacement="0.5"/>
    <ServoCablePlant name="servos"/>
    <MotionCaptureSensor name="mocap" sigma="0.1" seed="2016"/>
    <Node name="North">
        <MechanicalObject name="points" position="0 90 45"/>
        <CableActuator name="north" pullPoint="0 15 -35" initialForce="@initialTension.value" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="West">
        <MechanicalObject name="points" position="-90 0 45"/>
        <CableActuator name="west" pullPoint="-15 0 -35" initialForce="@initialTension.value" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="South">
        <MechanicalObject name="points" position="0 -90 45"/>
        <CableActuator name="south" pullPoint="0 -15 -35" initialForce="@initialTension.value" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="East">
        <MechanicalObject name="points" position="90 0 45"/>
        <CableActuator name="east" pullPoint="15 0 -35" initialForce="@initialTension.value" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="Effector">
        <MechanicalObject name="points" position="0 0 125"/>
        <PositionEffector name="top" effectorGoal="0 0 125"/>
        <BarycentricMapping/>
    </Node>
</Node>
