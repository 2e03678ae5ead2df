#pragma once
// The force fields acting on one soft body, gathered as SOFA's context lookup finds them: those of
// the body's node, and those of its descendant nodes that hold no MechanicalObject of their own
// (the search does not enter a node that has one: another body, or a mapped point set). A force
// field of such a descendant node is a "subset field": it acts on the body's nodes with the
// tetrahedra of its own node's mesh, which must be tetrahedra of the body. The SoftRobots idiom
// (PneunetGripper: a stiffer layer added to the elements of a box):
//
//     <Node name="finger"> <MeshVTKLoader name="loader" .../> <MeshTopology src="@loader"/>
//         <MechanicalObject/> <TetrahedronFEMForceField youngModulus="500"/>
//         <BoxROI name="layer" box="..." strict="false"/>
//         <Node name="modelSubTopo">
//             <MeshTopology position="@../loader.position" tetrahedra="@../layer.tetrahedraInROI"/>
//             <TetrahedronFEMForceField youngModulus="1500"/>   <!-- added to the first on the layer -->
//
// The body's tetrahedra, the element pattern of its stiffness matrix (fem::SoftBodyModel), are
// those of the force fields of its node (all alike), or, with none there, those of its node's mesh.
// A subset field's tetrahedron is one of them when it has the same four nodes (in any order).
#include "fem/ForceField.h"

#include <string>
#include <vector>

namespace soro {

class Component;
class MechanicalObject;
class Scene;
namespace fem {
class TetForceField;
}

struct BodyForceField {
    const Component* component = nullptr;  // the scene component (for messages)
    const fem::TetForceField* field = nullptr;
    std::vector<int> bodyElements;  // per element of the field: its index in the body's tetrahedra
    bool isSubset = false;          // in a descendant node of the body's
};

struct BodyForceFields {
    std::vector<fem::Tet> tetrahedra;    // the body's tetrahedra (empty: no force field, no mesh)
    std::vector<BodyForceField> fields;  // the body node's, then the descendant nodes' in tree order
};

// The force fields of `body`, each initialised first. Throws SceneError (at the force field) for a
// field of the body's node whose tetrahedra differ from those of the node's other fields, for a
// subset field with a tetrahedron that is not one of the body's, and for a subset field of a body
// whose node has no tetrahedra.
BodyForceFields findBodyForceFields(const MechanicalObject& body, Scene& scene);

// For each tetrahedron of `tets`, the index of the tetrahedron of `in` with the same four nodes (in
// any order), or -1 if none. O((n + m) log m).
std::vector<int> findTetrahedra(const std::vector<fem::Tet>& tets, const std::vector<fem::Tet>& in);

}  // namespace soro
