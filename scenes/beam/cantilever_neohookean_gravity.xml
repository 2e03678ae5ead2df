<?xml version="1.0"?>
<!-- Neo-Hookean cantilever, dynamic, under its own weight (gravity), Rayleigh damping.
     Cantilever 100 x 10 x 10 mm (x along the beam), clamped at x = 0 (BoxROI + FixedConstraint),
     E = 150 kPa, nu = 0.45; mesh: beam.geo (Gmsh), beam_coarse.msh.
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 -9810 mm/s^2.
     Lumped mesh mass at 1000 kg/m^3 (10 g). What it shows: a soft beam drooping under gravity (the
     linear estimate q L^4/(8 E I) would be about 98 mm, far beyond small strain), settling to a
     large-deflection equilibrium; no tip load. -->
<Node name="root" gravity="0 0 -9810" dt="0.005">
    <Node name="Beam">
        <MeshLoader name="loader" filename="beam_coarse.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronHyperelasticFEMForceField name="fem" material="NeoHookean" youngModulus="150" poissonRatio="0.45"/>
        <MeshMatrixMass name="mass" massDensity="1e-6" lumping="true"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint name="fixed" indices="@clamp.indices"/>
        <EulerImplicitSolver name="solver" rayleighMass="2" rayleighStiffness="0.005" newtonIterations="3"/>
    </Node>
</Node>
