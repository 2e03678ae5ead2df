#include "softbody/BodyForceFields.h"

#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"
#include "softbody/SoftBodyParts.h"

#include <algorithm>
#include <numeric>

namespace soro {

namespace {

bool holdsMechanicalObject(const Node& node) {
    for (const auto& c : node.getComponents())
        if (dynamic_cast<const MechanicalObject*>(c.get())) return true;
    return false;
}

struct FoundField {
    Component* component;
    bool isSubset;
};

// The force fields of `node` and of its descendants without a MechanicalObject, in tree order.
void collectForceFields(const Node& node, bool isBodyNode, std::vector<FoundField>& out) {
    for (const auto& c : node.getComponents())
        if (dynamic_cast<const SoftForceField*>(c.get())) out.push_back({c.get(), !isBodyNode});
    for (const auto& child : node.getChildren())
        if (!holdsMechanicalObject(*child)) collectForceFields(*child, false, out);
}

std::string formatNodes(const fem::Tet& t) {
    return std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " " + std::to_string(t[3]);
}

}  // namespace

std::vector<int> findTetrahedra(const std::vector<fem::Tet>& tets, const std::vector<fem::Tet>& in) {
    // The node sets of `in` as sorted quadruples, with their indices, sorted.
    auto nodeSet = [](fem::Tet t) {
        std::sort(t.begin(), t.end());
        return t;
    };
    std::vector<std::pair<fem::Tet, int>> sets(in.size());
    for (size_t e = 0; e < in.size(); ++e) sets[e] = {nodeSet(in[e]), static_cast<int>(e)};
    std::sort(sets.begin(), sets.end());
    // One binary search per tetrahedron (the first of equal sets: the lowest index).
    std::vector<int> found(tets.size(), -1);
    for (size_t e = 0; e < tets.size(); ++e) {
        const std::pair<fem::Tet, int> key{nodeSet(tets[e]), -1};
        const auto it = std::lower_bound(sets.begin(), sets.end(), key);
        if (it != sets.end() && it->first == key.first) found[e] = it->second;
    }
    return found;
}

BodyForceFields findBodyForceFields(const MechanicalObject& body, Scene& scene) {
    BodyForceFields result;
    std::vector<FoundField> found;
    collectForceFields(*body.getNode(), true, found);
    std::string bodyTetrahedra;  // where the body's tetrahedra come from, for messages

    // The fields of the body's node: one set of tetrahedra, the body's.
    for (const FoundField& f : found) {
        if (f.isSubset) continue;
        scene.requireInitialized(*f.component);
        const fem::TetForceField& field = dynamic_cast<const SoftForceField&>(*f.component).getForceField();
        const std::vector<fem::Tet>& tets = field.getElements().getTetrahedra();
        if (result.fields.empty()) {
            result.tetrahedra = tets;
            bodyTetrahedra = "those of " + f.component->describe() + " in " + body.getNode()->getPath();
        } else if (tets != result.tetrahedra) {
            f.component->fail("its tetrahedra differ from those of the other force fields of the node");
        }
        std::vector<int> all(tets.size());
        std::iota(all.begin(), all.end(), 0);
        result.fields.push_back({f.component, &field, std::move(all), false});
    }
    const bool hasSubsets = std::any_of(found.begin(), found.end(), [](const FoundField& f) { return f.isSubset; });
    if (!hasSubsets) return result;

    // Without a field there, the tetrahedra of the body's node's mesh.
    std::string ambiguity;
    if (result.fields.empty())
        if (const MeshSource* mesh = findNodeMesh(body, scene, ambiguity); mesh && !mesh->getTetrahedra().empty()) {
            result.tetrahedra = mesh->getTetrahedra();
            const auto* source = dynamic_cast<const Component*>(mesh);
            bodyTetrahedra = "those of " + (source ? source->describe() : std::string("the mesh")) + " in " + body.getNode()->getPath();
        }

    // The subset fields: each tetrahedron one of the body's.
    for (const FoundField& f : found) {
        if (!f.isSubset) continue;
        scene.requireInitialized(*f.component);
        const fem::TetForceField& field = dynamic_cast<const SoftForceField&>(*f.component).getForceField();
        if (result.tetrahedra.empty())
            f.component->fail("acts on " + body.describe() + " of " + body.getNode()->getPath() + ", which has no tetrahedra" +
                              (ambiguity.empty() ? std::string() : " (" + ambiguity + ")") +
                              ": a force field in a child node takes a subset of the body's, so the body's node needs its "
                              "tetrahedral mesh (a MeshTopology) or a force field on all of them");
        const std::vector<fem::Tet>& tets = field.getElements().getTetrahedra();
        std::vector<int> index = findTetrahedra(tets, result.tetrahedra);
        for (size_t e = 0; e < tets.size(); ++e)
            if (index[e] < 0)
                f.component->fail("tetrahedron " + std::to_string(e) + " of its node's mesh (nodes " + formatNodes(tets[e]) +
                                  ") is not a tetrahedron of " + body.describe() + " (" + bodyTetrahedra +
                                  "): a force field in a child node acts on some of the body's tetrahedra, e.g. "
                                  "tetrahedra=\"@../box.tetrahedraInROI\" from a BoxROI of the body's node");
        result.fields.push_back({f.component, &field, std::move(index), true});
    }
    return result;
}

}  // namespace soro
