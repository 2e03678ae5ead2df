#include "softbody/registerComponents.h"

#include "softbody/BoundaryConditions.h"
#include "softbody/Masses.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"
#include "softbody/TetrahedronFEMForceField.h"

namespace soro {

void registerSoftBodyComponents(Registry& r) {
    r.setModule("softbody");
    r.add<MeshTopology>("MeshTopology", "Tetrahedra and triangles used by the force fields, masses and mappings of its node");
    r.add<MechanicalObject>("MechanicalObject", "The nodes of a soft body: rest positions, and positions and velocities in the State");
    r.add<TetrahedronFEMForceField>("TetrahedronFEMForceField", "Linear (small) or corotational (large, polar) elasticity on tetrahedra");
    r.add<TetrahedronHyperelasticFEMForceField>("TetrahedronHyperelasticFEMForceField", "NeoHookean or St Venant-Kirchhoff hyperelasticity on tetrahedra");
    r.add<UniformMass>("UniformMass", "The same mass on every node (totalMass or vertexMass)");
    r.add<MeshMatrixMass>("MeshMatrixMass", "Mass from a density on the tetrahedra, consistent or lumped");
    r.add<FixedConstraint>("FixedConstraint", "Nodes that do not move (projected out of the system)");
    r.add<PartialFixedConstraint>("PartialFixedConstraint", "Nodes held along some axes only (fixedDirections), e.g. on symmetry planes");
    r.add<BoxROI>("BoxROI", "Indices of the points inside boxes (for indices=\"@box.indices\")");
    r.add<ConstantForceField>("ConstantForceField", "Constant nodal forces (forces per node or a total force)");
    r.add<RestShapeSpringsForceField>("RestShapeSpringsForceField", "Springs pulling nodes back to their rest positions");
}

}  // namespace soro
