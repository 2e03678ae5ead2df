<?xml version="1.0"?>
<!-- soro Diamond robot (our own design, docs/diamond.md) under its own weight: the soft body only.
     Cable-driven parallel soft robot in the spirit of Zhang et al. 2016 (the SoftRobots "Diamond"):
     a base column on the axis, four legs (north +y, west -x, south -y, east +x) meeting in a top hub
     that holds the effector point (0, 0, 125). Mesh: diamond.geo (Gmsh), diamond.msh.
     Units: mm, kg, s (forces in mN, stresses and Young's moduli in kPa); gravity 0 0 -9810 mm/s^2.
     Silicone E = 180 kPa, nu = 0.45, corotational linear elasticity; total mass 0.5 kg spread evenly
     over the nodes (UniformMass). The base column is clamped: every node in the box
     (-16,-16,-41)-(16,16,46). What it shows: the static equilibrium under gravity: 2687 nodes,
     8969 tetrahedra, 496 fixed nodes; the top sags by about 12 mm (docs/diamond.md). -->
<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Node name="Diamond">
        <MeshGmshLoader name="loader" filename="diamond.msh"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField name="fem" method="large" youngModulus="180" poissonRatio="0.45"/>
        <UniformMass name="mass" totalMass="0.5"/>
        <BoxROI name="base" box="-16 -16 -41 16 16 46"/>
        <FixedConstraint name="fixed" indices="@base.indices"/>
        <StaticSolver name="solver"/>
    </Node>
</Node>
