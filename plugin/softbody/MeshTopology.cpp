#include "softbody/MeshTopology.h"

#include "core/Scene.h"
#include "softbody/BoundaryConditions.h"

namespace soro {

void MeshTopology::init(Scene& scene) {
    if (src.get()) {
        auto* source = dynamic_cast<const MeshSource*>(src.get());
        if (!source) fail(src, "'" + src.getLinkText() + "' is " + src->describe() + ", not a mesh (MeshLoader or MeshTopology)");
        if (position.isSet() || tetrahedra.isSet() || triangles.isSet())
            fail(src, "give either src or position/tetrahedra/triangles, not both");
        scene.requireInitialized(*src.get());
        position.set(source->getPositions());
        tets_ = source->getTetrahedra();
        triangles_ = source->getTriangles();
        tetrahedra.set(flattenTetrahedra(tets_));
        triangles.set(flattenTriangles(triangles_));
        return;
    }
    // Given lists: whole elements, indices within the positions.
    const int n = static_cast<int>(position.get().size());
    if (tetrahedra.get().size() % 4 != 0)
        fail(tetrahedra, "expected 4 indices per tetrahedron, got " + std::to_string(tetrahedra.get().size()) + " indices");
    if (triangles.get().size() % 3 != 0)
        fail(triangles, "expected 3 indices per triangle, got " + std::to_string(triangles.get().size()) + " indices");
    for (int index : tetrahedra.get())
        if (index >= n) fail(tetrahedra, "index " + std::to_string(index) + " is out of range (" + std::to_string(n) + " positions)");
    for (int index : triangles.get())
        if (index >= n) fail(triangles, "index " + std::to_string(index) + " is out of range (" + std::to_string(n) + " positions)");
    const auto& t = tetrahedra.get();
    for (size_t i = 0; i < t.size(); i += 4) tets_.push_back({t[i], t[i + 1], t[i + 2], t[i + 3]});
    const auto& f = triangles.get();
    for (size_t i = 0; i < f.size(); i += 3) triangles_.push_back({f[i], f[i + 1], f[i + 2]});
}

const MeshSource* findNodeMesh(const Component& user, Scene& scene, std::string& ambiguity) {
    const MeshSource* topology = nullptr;
    const MeshSource* loader = nullptr;
    int topologies = 0, loaders = 0;
    for (const auto& c : user.getNode()->getComponents()) {
        if (auto* t = dynamic_cast<const MeshTopology*>(c.get())) {
            scene.requireInitialized(*c);
            topology = t;
            ++topologies;
        } else if (auto* m = dynamic_cast<const MeshSource*>(c.get())) {
            scene.requireInitialized(*c);
            loader = m;
            ++loaders;
        }
    }
    ambiguity.clear();
    if (topologies > 1) ambiguity = "the node holds several MeshTopology components; name one with a link";
    else if (topologies == 0 && loaders > 1) ambiguity = "the node holds several mesh loaders and no MeshTopology; add <MeshTopology src=\"@loader\"/>";
    if (!ambiguity.empty()) return nullptr;
    return topology ? topology : loader;
}

const MeshSource* findNodeMesh(const Component& user, Scene& scene) {
    std::string ambiguity;
    const MeshSource* mesh = findNodeMesh(user, scene, ambiguity);
    if (!ambiguity.empty()) user.fail(ambiguity);
    return mesh;
}

const MeshSource& findNodeTetrahedra(const Component& user, Scene& scene) {
    const MeshSource* mesh = findNodeMesh(user, scene);
    if (!mesh) user.fail("needs tetrahedra: add a MeshTopology (or a mesh loader) to its node");
    if (mesh->getTetrahedra().empty()) {
        // Tetrahedra from a data link (a BoxROI's tetrahedraInROI): say where the empty list comes from.
        const auto* topology = dynamic_cast<const MeshTopology*>(mesh);
        if (topology && !topology->tetrahedra.getLinkText().empty()) {
            const std::string& link = topology->tetrahedra.getLinkText();
            const size_t slash = link.rfind('/');
            std::string error;
            const Component* from = resolveComponentLink(*topology->getNode(), link.substr(0, link.find('.', slash == std::string::npos ? 0 : slash)), error);
            const auto* box = dynamic_cast<const BoxROI*>(from);
            user.fail("needs tetrahedra, but " + topology->describe() + " has none: its tetrahedra=\"" + link + "\" is empty" +
                      (box ? ": " + box->explainNoTetrahedra() : std::string()));
        }
        const auto* source = dynamic_cast<const Component*>(mesh);
        user.fail("needs tetrahedra, but " + (source ? source->describe() : std::string("the node's mesh")) + " has none (" +
                  std::to_string(mesh->getPositions().size()) + " points, " + std::to_string(mesh->getTriangles().size()) +
                  " triangles): a surface mesh, or a mesh file cut short?");
    }
    return *mesh;
}

}  // namespace soro
