#include "softbody/MeshTopology.h"

#include "core/Scene.h"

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

const MeshSource* findNodeMesh(const Component& user, Scene& scene) {
    const MeshSource* topology = nullptr;
    const MeshSource* loader = nullptr;
    int loaders = 0;
    for (const auto& c : user.getNode()->getComponents()) {
        if (auto* t = dynamic_cast<const MeshTopology*>(c.get())) {
            if (topology) user.fail("the node holds several MeshTopology components; name one with a link");
            scene.requireInitialized(*c);
            topology = t;
        } else if (auto* m = dynamic_cast<const MeshSource*>(c.get())) {
            scene.requireInitialized(*c);
            loader = m;
            ++loaders;
        }
    }
    if (topology) return topology;
    if (loaders > 1) user.fail("the node holds several mesh loaders and no MeshTopology; add <MeshTopology src=\"@loader\"/>");
    return loader;
}

const MeshSource& findNodeTetrahedra(const Component& user, Scene& scene) {
    const MeshSource* mesh = findNodeMesh(user, scene);
    if (!mesh) user.fail("needs tetrahedra: add a MeshTopology (or a mesh loader) to its node");
    if (mesh->getTetrahedra().empty()) {
        const auto* source = dynamic_cast<const Component*>(mesh);
        user.fail("needs tetrahedra, but " + (source ? source->describe() : std::string("the node's mesh")) + " has none (" +
                  std::to_string(mesh->getPositions().size()) + " points, " + std::to_string(mesh->getTriangles().size()) +
                  " triangles): a surface mesh, or a mesh file cut short?");
    }
    return *mesh;
}

}  // namespace soro
