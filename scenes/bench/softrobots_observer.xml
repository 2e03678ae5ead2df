<?xml version="1.0"?>
<!-- Benchmark for `soro bench constraint`: the dynamic observer set-up on the real SoftRobots Diamond
     mesh (reference data outside the repository: ../shared/data/softrobots-diamond/, LGPL-3.0, see its
     README; 1628 nodes, 4147 tetrahedra). Mesh, transform, fixed box, cable points and effector as in
     scenes/diamond/softrobots_mesh.xml: rotated 90 degrees about x and moved 35 mm up as in the
     SoftRobots scene, fixed box (-15,-15,-40)-(15,15,10), gravity, corotational "large",
     E = 180 kPa, nu = 0.45, 0.5 kg. Dynamic instead of quasi-static: EulerImplicitSolver (dt = 0.01 s,
     Rayleigh damping 0.1 s on K and 0.1 1/s on M). The north cable is shortened by 20 mm at
     0.02 mm per sample, so the ramp ends at sample 1000 (t = 10 s); west, south and east are
     two-sided and hold their rest lengths. A PositionEffector observes the top (0, 0, 125).
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 -9810 mm/s^2.
     Cable tensions lambda are forces in mN (SOFA reports impulses lambda*dt). -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Node name="Diamond">
        <MeshVTKLoader name="loader" filename="../../../shared/data/softrobots-diamond/diamond.vtk" rotation="90 0 0" translation="0 0 35"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="180" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.5"/>
        <BoxROI name="base" box="-15 -15 -40 15 15 10"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <EulerImplicitSolver name="solver" rayleighStiffness="0.1" rayleighMass="0.1"/>
        <ConstraintSolver name="constraints"/>
        <Node name="North">
            <MechanicalObject name="points" position="0 97 45"/>
            <CableConstraint name="north" pullPoint="0 10 30" value="15" maxDispVariation="0.015"/>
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
        <Node name="Effector">
            <MechanicalObject name="points" position="0 0 125"/>
            <PositionEffector name="top" effectorGoal="0 0 125"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>
