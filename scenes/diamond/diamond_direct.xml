<?xml version="1.0"?>
<!-- soro Diamond robot (our own design, docs/diamond.md), direct actuation: the north cable is
     shortened by 20 mm (1 mm per sample, so it is reached at sample 20), the west, south and east
     cables hold their rest lengths (two-sided, as SOFA's default cables). The base is clamped.
     Silicone E = 180 kPa, nu = 0.45, corotational ("large"), 0.5 kg, quasi-static.
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 -9810 mm/s^2.
     Cable tensions lambda are forces in mN (SOFA reports impulses lambda*dt). -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Node name="Diamond">
        <MeshGmshLoader name="loader" filename="diamond.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="180" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.5"/>
        <BoxROI name="base" box="-16 -16 -31 16 16 10"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <StaticSolver name="solver"/>
        <ConstraintSolver name="constraints"/>
        <Node name="North">
            <MechanicalObject name="points" position="0 97 45"/>
            <CableConstraint name="north" pullPoint="0 10 30" value="20" maxDispVariation="1"/>
            <BarycentricMapping/>
        </Node>
        <Node name="West">
            <MechanicalObject name="points" position="-97 0 45"/>
            <CableConstraint name="west" pullPoint="-10 0 30" value="0" minForce="-1e9"/>
            <BarycentricMapping/>
        </Node>
        <Node name="South">
            <MechanicalObject name="points" position="0 -97 45"/>
            <CableConstraint name="south" pullPoint="0 -10 30" value="0" minForce="-1e9"/>
            <BarycentricMapping/>
        </Node>
        <Node name="East">
            <MechanicalObject name="points" position="97 0 45"/>
            <CableConstraint name="east" pullPoint="10 0 30" value="0" minForce="-1e9"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>
