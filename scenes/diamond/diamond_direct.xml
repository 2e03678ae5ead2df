<?xml version="1.0"?>
<!-- soro Diamond robot (our own design, docs/diamond.md), direct actuation: the north cable is
     shortened to 20 mm, by at most 1 mm per sample (maxDispVariation); the west, south and east
     cables hold their rest lengths (two-sided, as SOFA's default cables). Each cable runs from its
     knee centre down to a pull point on the base column, 5 mm above its bottom. The base is clamped.
     Silicone E = 180 kPa, nu = 0.45, corotational ("large"), 0.5 kg, gravity, quasi-static.
     Gravity (applied at sample 1) already shortens the north cable by about 5 mm (it goes slack, it
     cannot push), so the pull starts from there and reaches 20 mm at sample 16 with a tension of
     1.86 N; the top (0, 0, 125) then has moved by (-0.1, 16.3, -12.9) mm: north (+y) and down
     (diamond_effector.xml writes it; docs/diamond.md).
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
    </Node>
</Node>
