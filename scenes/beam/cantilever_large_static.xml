<?xml version="1.0"?>
<!-- Corotational (method="large", edge-frame rotation) static cantilever under a 2 mN tip load.
     Cantilever 100 x 10 x 10 mm (x along the beam), clamped at x = 0 (BoxROI + FixedConstraint),
     E = 150 kPa, nu = 0.45; mesh: beam.geo (Gmsh), beam_medium.msh.
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 0 mm/s^2.
     What it shows: at this moderate load (tip deflection about 4% of the length) the corotational
     model stays close to the linear one; with a large load (tests/validation) it stiffens. -->
<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <MeshLoader name="loader" filename="beam_medium.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="150" poissonRatio="0.45"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint name="fixed" indices="@clamp.indices"/>
        <BoxROI name="tip" box="99.999 -1 -1 101 11 11"/>
        <ConstantForceField name="load" indices="@tip.indices" totalForce="0 0 -2"/>
        <StaticSolver name="solver"/>
    </Node>
</Node>
