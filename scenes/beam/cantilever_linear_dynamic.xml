<?xml version="1.0"?>
<!-- Linear cantilever, dynamic: a 2 mN tip load applied suddenly at t = 0, undamped backward Euler.
     Cantilever 100 x 10 x 10 mm (x along the beam), clamped at x = 0 (BoxROI + FixedConstraint),
     E = 150 kPa, nu = 0.45; mesh: beam.geo (Gmsh), beam_coarse.msh.
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 0 mm/s^2.
     Consistent mass (MeshMatrixMass, 1000 kg/m^3 = 1e-6 kg/mm^3) on the coarse mesh. What it shows:
     free vibration about the loaded equilibrium at the first bending frequency of (K, M), 3.12 Hz
     on this mesh (tests/validation checks the period against the eigenproblem); dt = 1 ms gives
     about 320 samples per period, so backward Euler lengthens the period by about
     (omega dt)^2/3 = 1.3e-4 and damps the amplitude by about 6% per period. -->
<Node name="root" gravity="0 0 0" dt="0.001">
    <Node name="Beam">
        <MeshLoader name="loader" filename="beam_coarse.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="small" youngModulus="150" poissonRatio="0.45"/>
        <MeshMatrixMass name="mass" massDensity="1e-6"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint name="fixed" indices="@clamp.indices"/>
        <BoxROI name="tip" box="99.999 -1 -1 101 11 11"/>
        <ConstantForceField name="load" indices="@tip.indices" totalForce="0 0 -2"/>
        <EulerImplicitSolver name="solver" newtonIterations="1"/>
    </Node>
</Node>
