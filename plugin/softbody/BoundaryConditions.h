#pragma once
// Loads and boundary conditions of the node's soft body, with SOFA's names.
//   FixedConstraint indices: those nodes do not move (their DOFs are projected out of the system).
//   PartialFixedConstraint indices|fixAll fixedDirections: only the flagged axes of those nodes are
//     held (x, y, z: 1 fixed, 0 free), e.g. "1 0 0" for a symmetry plane x = const; the DOFs
//     3*node + axis are projected out as FixedConstraint's are.
//   BoxROI box strict: the indices of the rest positions inside one or more boxes, for
//     indices="@box.indices" (a point is inside when it is inside, or on the boundary of, any box);
//     and, when its node has a tetrahedral mesh (its MeshTopology or loader, as findNodeMesh finds
//     it), the tetrahedra inside them, for a MeshTopology tetrahedra="@box.tetrahedraInROI" of a
//     child node whose force field stiffens that region:
//       strict="true" (default): a tetrahedron is inside when all 4 of its nodes are (each inside
//         one of the boxes: the tetrahedra whose nodes are all in `indices`);
//       strict="false": when its centroid (the mean of its 4 nodes) is inside a box.
//     That is SOFA's documented rule for BoxROI.strict ("If true, an element is inside the box if
//     all of its nodes are inside. If False, only the center point of the element is checked.").
//     The README of ../shared/data/softrobots-pneunet says of the PneuNet tutorial's strict="false"
//     "a tetrahedron touching the box counts"; SOFA's documented rule, the centroid, is what is
//     implemented: a tetrahedron with some nodes in the box and its centroid outside is not
//     selected. On that mesh the box (-100, 22.5, -8)-(-19, 28, 8) holds no node at all (the
//     layer's tetrahedra straddle it): of the 1195 tetrahedra, 100 have their centroid inside,
//     none has all its nodes (strict="true") or any node inside (tests/softbody/test_boxroi.cpp).
//     The tetrahedra are those of the node's mesh, their nodes taken at the selected points
//     (position, or the rest positions). Without a tetrahedral mesh in the node (or with several
//     candidates, e.g. two loaders and no MeshTopology), tetrahedraInROI and
//     tetrahedronIndices are empty, and a force field whose tetrahedra come from them reports it
//     (findNodeTetrahedra); strict is then an error, having nothing to apply to.
//   ConstantForceField indices forces|totalForce: constant nodal forces (mN); totalForce is shared
//     equally by the indices.
//   RestShapeSpringsForceField stiffness indices: springs pulling nodes back to their rest positions.
#include "core/Component.h"
#include "softbody/SoftBodyParts.h"

namespace soro {

class MechanicalObject;

class FixedConstraint : public Component, public SoftProjection {
public:
    Attr<std::vector<int>> indices{this, "indices", {}, "", "Fixed nodes (0-based, mesh order)", Check().required()};
    void init(Scene& scene) override;
    void addFixedDofs(std::vector<int>& dofs) const override;
};

class PartialFixedConstraint : public Component, public SoftProjection {
public:
    Attr<std::vector<int>> indices{this, "indices", {}, "", "Nodes whose flagged axes are fixed (0-based, mesh order)"};
    Attr<bool> fixAll{this, "fixAll", false, "", "Every node of the body (instead of indices)"};
    Attr<std::vector<int>> fixedDirections{this, "fixedDirections", {1, 1, 1}, "",
                                           "Fixed axes x y z: 1 fixed, 0 free (e.g. 1 0 0 holds x only)", Check().count({3}).range(0, 1)};
    void init(Scene& scene) override;
    void addFixedDofs(std::vector<int>& dofs) const override;

private:
    std::vector<int> nodes_;
};

class BoxROI : public Component {
public:
    Attr<std::vector<double>> box{this, "box", {}, "mm", "Boxes: xmin ymin zmin xmax ymax zmax, 6 numbers per box", Check().required()};
    Attr<std::vector<Vec3>> position{this, "position", {}, "mm", "Points to select from (default: rest positions of the node's MechanicalObject)"};
    Attr<bool> strict{this, "strict", true, "",
                      "Tetrahedra: true, inside when all 4 nodes are inside; false, when the centroid is inside (SOFA's rule)"};
    Attr<std::vector<int>> indices{this, "indices", {}, "", "Indices of the points inside any box", Check().output()};
    Attr<std::vector<int>> tetrahedraInROI{this, "tetrahedraInROI", {}, "",
                                           "The tetrahedra of the node's mesh inside the boxes, 4 node indices each (see strict)",
                                           Check().output()};
    Attr<std::vector<int>> tetrahedronIndices{this, "tetrahedronIndices", {}, "",
                                              "Indices in the node's mesh of the tetrahedra in tetrahedraInROI", Check().output()};
    void init(Scene& scene) override;
    // Why tetrahedraInROI is empty, for the messages of the components that need tetrahedra:
    // "BoxROI 'b' has no tetrahedra to select from: ..." or "BoxROI 'b' selects none of the N
    // tetrahedra of ...". Empty when tetrahedraInROI is not.
    std::string explainNoTetrahedra() const;

private:
    std::string tetrahedraSource_;  // describe() of the mesh the tetrahedra come from ("" if none)
    std::string ambiguity_;         // why the node has no single mesh ("" if it has one or none)
    size_t meshTetrahedra_ = 0;     // tetrahedra in that mesh
};

class ConstantForceField : public Component, public SoftLoad {
public:
    Attr<std::vector<int>> indices{this, "indices", {}, "", "Loaded nodes (default: all)"};
    Attr<std::vector<Vec3>> forces{this, "forces", {}, "mN", "Force per node: one for all, or one per index"};
    Attr<Vec3> totalForce{this, "totalForce", Vec3::Zero(), "mN", "Total force shared equally by the indices (instead of forces)"};
    void init(Scene& scene) override;
    void addExternalForce(Eigen::VectorXd& f) const override;

private:
    std::vector<int> nodes_;
    std::vector<Vec3> nodeForces_;
};

class RestShapeSpringsForceField : public Component, public SoftRestSprings {
public:
    Attr<std::vector<double>> stiffness{this, "stiffness", {}, "mN/mm", "Spring stiffness: one value or one per index",
                                        Check().required().nonNegative()};
    Attr<std::vector<int>> indices{this, "indices", {}, "", "Nodes held by springs (default: all)"};
    void init(Scene& scene) override;
    void addRestStiffness(Eigen::VectorXd& k) const override;

private:
    std::vector<int> nodes_;
    std::vector<double> nodeStiffness_;
};

}  // namespace soro
