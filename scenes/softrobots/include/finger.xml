<?xml version="1.0"?>
<!-- The SoftRobots cable-driven finger of the CableGripper tutorial in soro's vocabulary, from its
     published set-up (facts in ../shared/data/softrobots-finger/README.md): the volume mesh
     finger.vtk (158 nodes, read from the reference data outside the repository) moved by (1, 0, 0)
     as the tutorial's scene does, SOFA's TetrahedronFEMForceField "large" with E = 18000 kPa,
     nu = 0.3, 0.5 kg, fixed in the box (-5, 0, 0)-(10, 15, 20); one cable along the U-shaped route
     of cable.json (14 points, moved by (1, 0, 0) with the finger), pulled from (0, 0, 0), its first
     point the one next to the pull point; one-sided (minForce 0; the tutorial's keyboard never
     lets the displacement go below 0). Command: the Value pull (mm of shortening) of the including
     scene, at most 1 mm per sample (the tutorial's key press). Effector: the fingertip point
     (-90, 12.5, 7.5) mm, inside the mesh near its end.
     A Group: included into the body's node by finger_static.xml and finger_dynamic.xml, which add
     the solvers. Units mm, kg, s (mN, kPa). -->
<Group>
    <MeshVTKLoader name="loader" filename="../../../../shared/data/softrobots-finger/finger.vtk" translation="1 0 0"/>
    <MeshTopology name="topology" src="@loader"/>
    <MechanicalObject name="dofs" src="@loader"/>
    <TetrahedronFEMForceField name="fem" method="large" youngModulus="18000" poissonRatio="0.3"/>
    <UniformMass name="mass" totalMass="0.5"/>
    <BoxROI name="base" box="-5 0 0 10 15 20"/>
    <FixedConstraint name="fixed" indices="@base.indices"/>
    <Node name="Cable">
        <MechanicalObject name="points" position="-16.5 12.5 2.5  -31.5 12.5 2.5  -46.5 12.5 2.5  -61.5 12.5 2.5  -76.5 12.5 2.5  -82.5 12.5 4.5  -84.5 12.5 6.5  -84.5 12.5 8.5  -82.5 12.5 10.5  -76.5 12.5 12.5  -61.5 12.5 12.5  -46.5 12.5 12.5  -31.5 12.5 12.5  -16.5 12.5 12.5"/>
        <CableConstraint name="cable" pullPoint="0 0 0" value="@pull.value" maxDispVariation="1"/>
        <BarycentricMapping/>
    </Node>
    <Node name="Effector">
        <MechanicalObject name="points" position="-90 12.5 7.5"/>
        <PositionEffector name="tip" effectorGoal="-90 12.5 7.5"/>
        <BarycentricMapping/>
        <WriteState name="tipState" filename="finger_tip.csv"/>
    </Node>
</Group>
