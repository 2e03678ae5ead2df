<?xml version="1.0"?>
<!-- soro Diamond robot, direct actuation as diamond_direct.xml, with a position effector at the top
     (0, 0, 125) whose position, W_ea, W_aa and the cable states are written every sample
     (ConstraintMonitor: constraints.jsonl; WriteState: the soft body at the last sample,
     diamond_effector.csv), and the Jacobian J = W_ea W_aa^+ analysed (JacobianAnalysis: singular
     values, near-singular warnings).
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 -9810 mm/s^2.
     Cable tensions lambda are forces in mN (SOFA reports impulses lambda*dt). -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Node name="Diamond">
        <MeshGmshLoader name="loader" filename="diamond.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <!-- formulation energy: the constrained quasi-static Newton needs the exact tangent here (on
             SOFA's R K0 R^T it converges linearly, 0.76-0.95 per iteration, and runs out of iterations) -->
        <TetrahedronFEMForceField name="fem" method="large" formulation="energy" youngModulus="180" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.5"/>
        <BoxROI name="base" box="-16 -16 -41 16 16 46"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <ConstraintMonitor name="monitor"/>
        <JacobianAnalysis name="jacobian"/>
        <Node name="North">
            <MechanicalObject name="points" position="0 90 45"/>
            <CableConstraint name="north" pullPoint="0 15 -35" value="20" maxDispVariation="1"/>
            <BarycentricMapping/>
        </Node>
        <Node name="West">
            <MechanicalObject name="points" position="-90 0 45"/>
            <CableConstraint name="west" pullPoint="-15 0 -35" value="0" minForce="-1e9"/>
            <BarycentricMapping/>
        </Node>
        <Node name="South">
            <MechanicalObject name="points" position="0 -90 45"/>
            <CableConstraint name="south" pullPoint="0 -15 -35" value="0" minForce="-1e9"/>
            <BarycentricMapping/>
        </Node>
        <Node name="East">
            <MechanicalObject name="points" position="90 0 45"/>
            <CableConstraint name="east" pullPoint="15 0 -35" value="0" minForce="-1e9"/>
            <BarycentricMapping/>
        </Node>
        <Node name="Effector">
            <MechanicalObject name="points" position="0 0 125"/>
            <PositionEffector name="top" effectorGoal="0 0 125"/>
            <BarycentricMapping/>
        </Node>
        <WriteState name="state" filename="diamond_effector.csv" at="end"/>
    </Node>
</Node>
