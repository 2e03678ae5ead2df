<?xml version="1.0"?>
<!-- The SoftRobots Diamond (the four-legged parallel robot of the seed paper) in soro's vocabulary,
     from the published set-up of the SoftRobots tutorial (facts in
     ../shared/data/softrobots-diamond/README.md; SOFA v25.06's results on it in
     ../shared/data/sofa-diamond-reference/): its mesh (1628 nodes, 4147 tetrahedra, read from the
     reference data outside the repository) rotated 90 degrees about x and moved 35 mm up
     (x' = x, y' = -z, z' = y + 35), SOFA's TetrahedronFEMForceField "large" with E = 180 kPa,
     nu = 0.45, 0.5 kg, the base fixed in the box (-15,-15,-40)-(15,15,10) (58 nodes).
     Cables north, west, south, east from (0,97,45), (-97,0,45), (0,-97,45), (97,0,45) (slightly
     outside the mesh: bound to the tetrahedron with the nearest centroid, as SOFA does), pulled
     from (0,10,30), (-10,0,30), (0,-10,30), (10,0,30); two-sided as in SOFA's scene (minForce
     -1e9: SOFA's default cable has no minForce and may push). Commands: the Values pullNorth ...
     pullEast (mm of shortening) of the including scene. Effector point (0,0,125).
     A Group: included into the body's node by diamond_static.xml and diamond_dynamic.xml, which add
     the solvers. Units mm, kg, s (mN, kPa). -->
<Group>
    <MeshVTKLoader name="loader" filename="../../../../shared/data/softrobots-diamond/diamond.vtk" rotation="90 0 0" translation="0 0 35"/>
    <MeshTopology name="topology" src="@loader"/>
    <MechanicalObject name="dofs" src="@loader"/>
    <TetrahedronFEMForceField name="fem" method="large" youngModulus="180" poissonRatio="0.45"/>
    <UniformMass name="mass" totalMass="0.5"/>
    <BoxROI name="base" box="-15 -15 -40 15 15 10"/>
    <FixedConstraint name="fixed" indices="@base.indices"/>
    <Node name="North">
        <MechanicalObject name="points" position="0 97 45"/>
        <CableConstraint name="north" pullPoint="0 10 30" value="@pullNorth.value" minForce="-1e9" maxDispVariation="@maxDispVariation.value"/>
        <BarycentricMapping/>
    </Node>
    <Node name="West">
        <MechanicalObject name="points" position="-97 0 45"/>
        <CableConstraint name="west" pullPoint="-10 0 30" value="@pullWest.value" minForce="-1e9" maxDispVariation="@maxDispVariation.value"/>
        <BarycentricMapping/>
    </Node>
    <Node name="South">
        <MechanicalObject name="points" position="0 -97 45"/>
        <CableConstraint name="south" pullPoint="0 -10 30" value="@pullSouth.value" minForce="-1e9" maxDispVariation="@maxDispVariation.value"/>
        <BarycentricMapping/>
    </Node>
    <Node name="East">
        <MechanicalObject name="points" position="97 0 45"/>
        <CableConstraint name="east" pullPoint="10 0 30" value="@pullEast.value" minForce="-1e9" maxDispVariation="@maxDispVariation.value"/>
        <BarycentricMapping/>
    </Node>
    <Node name="Effector">
        <MechanicalObject name="points" position="0 0 125"/>
        <PositionEffector name="top" effectorGoal="0 0 125"/>
        <BarycentricMapping/>
        <WriteState name="topState" filename="diamond_top.csv"/>
    </Node>
</Group>
