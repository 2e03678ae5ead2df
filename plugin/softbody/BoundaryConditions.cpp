#include "softbody/BoundaryConditions.h"

#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"

#include <numeric>

namespace soro {

namespace {

// Node indices of an attribute, checked against the body (default: every node).
std::vector<int> checkedNodes(const Component& user, const Attr<std::vector<int>>& indices, int nodeCount, bool allByDefault) {
    if (!indices.isSet() && allByDefault) {
        std::vector<int> all(nodeCount);
        std::iota(all.begin(), all.end(), 0);
        return all;
    }
    for (int i : indices.get())
        if (i >= nodeCount)
            user.fail(indices, "index " + std::to_string(i) + " is out of range (the body has " + std::to_string(nodeCount) + " nodes)");
    return indices.get();
}

// "MeshTopology 'topology'", as messages name the mesh a component uses.
std::string describeMesh(const MeshSource& mesh) {
    const auto* component = dynamic_cast<const Component*>(&mesh);
    return component ? component->describe() : std::string("the node's mesh");
}

}  // namespace

void FixedConstraint::init(Scene& scene) {
    checkedNodes(*this, indices, findNodeMechanicalObject(*this, scene).getNodeCount(), false);
    if (indices.get().empty()) fail(indices, "no node to fix (an empty list; check the BoxROI it comes from)");
}

void FixedConstraint::addFixedDofs(std::vector<int>& dofs) const {
    for (int node : indices.get())
        for (int axis = 0; axis < 3; ++axis) dofs.push_back(3 * node + axis);
}

void PartialFixedConstraint::init(Scene& scene) {
    const int n = findNodeMechanicalObject(*this, scene).getNodeCount();
    if (fixAll.get() && indices.isSet()) fail(indices, "give either indices or fixAll=\"true\", not both");
    if (!fixAll.get() && !indices.isSet()) fail("give the nodes to hold: indices (e.g. \"@box.indices\") or fixAll=\"true\"");
    nodes_ = checkedNodes(*this, indices, n, fixAll.get());
    if (nodes_.empty()) fail(indices, "no node to fix (an empty list; check the BoxROI it comes from)");
    const auto& axes = fixedDirections.get();
    if (axes[0] == 0 && axes[1] == 0 && axes[2] == 0) fail(fixedDirections, "no direction is fixed (\"0 0 0\"): flag at least one axis");
}

void PartialFixedConstraint::addFixedDofs(std::vector<int>& dofs) const {
    for (int node : nodes_)
        for (int axis = 0; axis < 3; ++axis)
            if (fixedDirections.get()[axis]) dofs.push_back(3 * node + axis);
}

void BoxROI::init(Scene& scene) {
    if (box.get().empty() || box.get().size() % 6 != 0)
        fail(box, "expected 6 numbers per box (xmin ymin zmin xmax ymax zmax), got " + std::to_string(box.get().size()));
    const auto& b = box.get();
    for (size_t k = 0; k < b.size(); k += 6)
        for (int axis = 0; axis < 3; ++axis)
            if (b[k + axis] > b[k + 3 + axis])
                fail(box, "box " + std::to_string(k / 6) + ": min " + formatValue(b[k + axis]) + " > max " + formatValue(b[k + 3 + axis]) +
                              " along " + "xyz"[axis]);
    std::vector<Vec3> points = position.get();
    if (!position.isSet()) points = findNodeMechanicalObject(*this, scene).rest_position.get();
    // A point is selected when it lies inside (or on the boundary of) any box.
    auto insideAnyBox = [&b](const Vec3& p) {
        for (size_t k = 0; k < b.size(); k += 6)
            if (p.x() >= b[k] && p.y() >= b[k + 1] && p.z() >= b[k + 2] && p.x() <= b[k + 3] && p.y() <= b[k + 4] && p.z() <= b[k + 5])
                return true;
        return false;
    };
    std::vector<int> inside;
    for (size_t i = 0; i < points.size(); ++i)
        if (insideAnyBox(points[i])) inside.push_back(static_cast<int>(i));
    indices.set(inside);

    // Tetrahedra of the node's mesh (none when it has no mesh, or several candidates: the points
    // alone are still selected): all nodes inside (strict) or the centroid inside.
    const MeshSource* mesh = findNodeMesh(*this, scene, ambiguity_);
    if (!mesh || mesh->getTetrahedra().empty()) {
        if (strict.isSet())
            fail(strict, "applies to the tetrahedra of the node's mesh, but " +
                             (mesh ? describeMesh(*mesh) + " has none"
                                   : !ambiguity_.empty() ? "it has no single mesh (" + ambiguity_ + ")"
                                                         : "the node (" + getNode()->getPath() + ") has no mesh") +
                             ": remove strict, or add the tetrahedral MeshTopology to the node");
        return;
    }
    tetrahedraSource_ = describeMesh(*mesh);
    const std::vector<fem::Tet>& tets = mesh->getTetrahedra();
    meshTetrahedra_ = tets.size();
    std::vector<char> isInside(points.size(), 0);
    for (int i : inside) isInside[static_cast<size_t>(i)] = 1;
    std::vector<int> selected, corners;
    for (size_t e = 0; e < tets.size(); ++e) {
        const fem::Tet& t = tets[e];
        for (int node : t)
            if (node >= static_cast<int>(points.size()))
                fail("tetrahedron " + std::to_string(e) + " of " + tetrahedraSource_ + " has node " + std::to_string(node) + ", but the " +
                     std::to_string(points.size()) + " points to select from end at " + std::to_string(points.size() - 1));
        bool in = true;
        if (strict.get()) {
            for (int node : t) in = in && isInside[static_cast<size_t>(node)];
        } else {
            const Vec3 c = 0.25 * (points[t[0]] + points[t[1]] + points[t[2]] + points[t[3]]);
            in = insideAnyBox(c);
        }
        if (!in) continue;
        selected.push_back(static_cast<int>(e));
        corners.insert(corners.end(), t.begin(), t.end());
    }
    tetrahedraInROI.set(corners);
    tetrahedronIndices.set(selected);
}

std::string BoxROI::explainNoTetrahedra() const {
    if (!tetrahedronIndices.get().empty()) return "";
    if (!ambiguity_.empty()) return describe() + " has no tetrahedra to select from: " + ambiguity_;
    if (tetrahedraSource_.empty())
        return describe() + " has no tetrahedra to select from: its node (" + getNode()->getPath() +
               ") has no tetrahedral mesh (add the body's MeshTopology there)";
    return describe() + " selects none of the " + std::to_string(meshTetrahedra_) + " tetrahedra of " + tetrahedraSource_ + " (strict=\"" +
           (strict.get() ? "true\": all 4 nodes" : "false\": the centroid") + " inside a box; check box=\"" + formatValue(box.get()) +
           "\")";
}

void ConstantForceField::init(Scene& scene) {
    int n = findNodeMechanicalObject(*this, scene).getNodeCount();
    nodes_ = checkedNodes(*this, indices, n, true);
    if (forces.isSet() == totalForce.isSet()) fail("give exactly one of forces and totalForce");
    if (nodes_.empty()) fail(indices, "no node to load");
    if (totalForce.isSet()) {
        nodeForces_.assign(nodes_.size(), totalForce.get() / static_cast<double>(nodes_.size()));
    } else if (forces.get().size() == 1) {
        nodeForces_.assign(nodes_.size(), forces.get()[0]);
    } else if (forces.get().size() == nodes_.size()) {
        nodeForces_ = forces.get();
    } else {
        fail(forces, "expected 1 force or one per index (" + std::to_string(nodes_.size()) + "), got " + std::to_string(forces.get().size()));
    }
}

void ConstantForceField::addExternalForce(Eigen::VectorXd& f) const {
    for (size_t i = 0; i < nodes_.size(); ++i) f.segment<3>(3 * nodes_[i]) += nodeForces_[i];
}

void RestShapeSpringsForceField::init(Scene& scene) {
    nodes_ = checkedNodes(*this, indices, findNodeMechanicalObject(*this, scene).getNodeCount(), true);
    const auto& k = stiffness.get();
    if (k.size() == 1) nodeStiffness_.assign(nodes_.size(), k[0]);
    else if (k.size() == nodes_.size()) nodeStiffness_ = k;
    else fail(stiffness, "expected 1 value or one per index (" + std::to_string(nodes_.size()) + "), got " + std::to_string(k.size()));
}

void RestShapeSpringsForceField::addRestStiffness(Eigen::VectorXd& k) const {
    for (size_t i = 0; i < nodes_.size(); ++i) k.segment<3>(3 * nodes_[i]).array() += nodeStiffness_[i];
}

}  // namespace soro
