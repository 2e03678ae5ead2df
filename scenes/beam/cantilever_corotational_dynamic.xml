<?xml version="1.0"?>
<!-- Corotational (method="large") cantilever, dynamic: a 10 mN tip load applied suddenly, Rayleigh damping.
     Cantilever 100 x 10 x 10 mm (x along the beam), clamped at x = 0 (BoxROI + FixedConstraint),
     E = 150 kPa, nu = 0.45; mesh: beam.geo (Gmsh), beam_coarse.msh.
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 0 mm/s^2.
     Uniform mass 10 g (the beam at 1000 kg/m^3). What it shows: a damped swing (the linear static tip
     deflection on this coarse mesh would be about 10 mm) settling towards the static corotational shape. -->
<Node name="root" gravity="0 0 0" dt="0.005">
    <Node name="Beam">
        <MeshLoader name="loader" filename="beam_coarse.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint name="fixed" indices="@clamp.indices"/>
        <BoxROI name="tip" box="99.999 -1 -1 101 11 11"/>
        <ConstantForceField name="load" indices="@tip.indices" totalForce="0 0 -10"/>
        <EulerImplicitSolver name="solver" rayleighMass="1" rayleighStiffness="0.005" newtonIterations="2"/>
    </Node>
</Node>
