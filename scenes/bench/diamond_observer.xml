<?xml version="1.0"?>
<!-- Benchmark scene (soro bench constraint): the soro Diamond robot (scenes/diamond, docs/diamond.md)
     as a dynamic observer: backward Euler (one linearized step per sample, dt = 0.01 s, Rayleigh
     0.1/0.1), the north cable shortened along a 10 s ramp to 20 mm (0.02 mm per sample), the other
     three two-sided and held at their length, an effector at the top. Fast mode:
       --set Diamond/constraints.refactorEvery=100000 --set Diamond/constraints.refactorDisplacement=0.3
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 -9810 mm/s^2. -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Node name="Diamond">
        <MeshGmshLoader name="loader" filename="../diamond/diamond.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="180" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.5"/>
        <BoxROI name="base" box="-16 -16 -41 16 16 46"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <EulerImplicitSolver name="solver" rayleighStiffness="0.1" rayleighMass="0.1"/>
        <ConstraintSolver name="constraints"/>
        <Node name="North">
            <MechanicalObject name="points" position="0 90 45"/>
            <CableConstraint name="north" pullPoint="0 15 -35" value="20" maxDispVariation="0.02"/>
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
    </Node>
</Node>
