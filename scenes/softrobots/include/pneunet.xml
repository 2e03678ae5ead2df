<?xml version="1.0"?>
<!-- The SoftRobots PneuNet finger of the PneunetGripper tutorial in soro's vocabulary, from its
     published set-up (facts in ../shared/data/softrobots-pneunet/README.md): the volume mesh
     pneunetCutCoarse.vtk (376 nodes, 1195 tetrahedra, read from the reference data outside the
     repository), SOFA's TetrahedronFEMForceField "large" with E = 500 kPa, nu = 0.3 on every
     tetrahedron, 0.04 kg; a stiffer layer: the tetrahedra of the box (-100, 22.5, -8)-(-19, 28, 8)
     (BoxROI strict="false": SOFA's rule, the tetrahedron's centre in the box) get a second force
     field with E = 1500 kPa in a child node, added to the first; the nodes of the box
     (-10, 0, -20)-(0, 30, 20) held (the tutorial's RestShapeSpringsForceField of stiffness 1e12:
     here a FixedConstraint, its limit, which keeps the quasi-static tangent well conditioned); the
     cavity: the triangles of pneunetCavityCut.stl (912, closed, normals out of the air, 8887.5 mm3),
     mapped into the volume, a SurfacePressureConstraint (pressure in kPa, at least 0) that the
     including scene drives (an ActuatorSchedule, a controller).
     Pressure: SOFA's constraint values are impulses (value x dt); soro's lambda is the pressure
     itself (docs/constraints.md): the tutorial's keyboard range [0, 1.5] is taken here as kPa.
     Effector: the fingertip point (-113, 25, 0) mm, its height y (the one direction that the one actuator controls). A Group: included into the body's node by
     pneunet_finger.xml and pneunet_finger_dynamic.xml, which add the solvers. Units mm, kg, s
     (mN, kPa). -->
<Group>
    <MeshVTKLoader name="loader" filename="../../../../shared/data/softrobots-pneunet/pneunetCutCoarse.vtk"/>
    <MeshTopology name="topology" src="@loader"/>
    <MechanicalObject name="dofs" src="@loader"/>
    <UniformMass name="mass" totalMass="0.04"/>
    <TetrahedronFEMForceField name="fem" method="large" youngModulus="500" poissonRatio="0.3"/>
    <BoxROI name="stiffLayerBox" box="-100 22.5 -8 -19 28 8" strict="false"/>
    <Node name="StiffLayer">
        <MeshTopology name="topology" position="@../loader.position" tetrahedra="@../stiffLayerBox.tetrahedraInROI"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="1500" poissonRatio="0.3"/>
    </Node>
    <BoxROI name="base" box="-10 0 -20 0 30 20"/>
    <FixedConstraint name="fixed" indices="@base.indices"/>
    <Node name="Cavity">
        <MeshSTLLoader name="loader" filename="../../../../shared/data/softrobots-pneunet/pneunetCavityCut.stl"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="points" src="@loader"/>
        <SurfacePressureConstraint name="cavity" triangles="@topology.triangles" valueType="pressure" value="0" minPressure="0"/>
        <BarycentricMapping/>
    </Node>
    <Node name="Tip">
        <MechanicalObject name="points" position="-113 25 0"/>
        <PositionEffector name="tip" effectorGoal="-113 25 0" useDirections="0 1 0"/>
        <BarycentricMapping/>
    </Node>
</Group>
