#pragma once
// Loads and boundary conditions of the node's soft body, with SOFA's names.
//   FixedConstraint indices: those nodes do not move (their DOFs are projected out of the system).
//   PartialFixedConstraint indices|fixAll fixedDirections: only the flagged axes of those nodes are
//     held (x, y, z: 1 fixed, 0 free), e.g. "1 0 0" for a symmetry plane x = const; the DOFs
//     3*node + axis are projected out as FixedConstraint's are.
//   BoxROI box: the indices of the rest positions inside one or more boxes, for indices="@box.indices".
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
    Attr<std::vector<int>> indices{this, "indices", {}, "", "Indices of the points inside any box", Check().output()};
    void init(Scene& scene) override;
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
