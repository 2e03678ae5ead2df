#pragma once
// The tetrahedra (and surface triangles) that the force fields, masses and mappings of its node
// use, as in SOFA: `<MeshTopology src="@loader"/>` takes everything from a loader; otherwise
// `position`, `tetrahedra` and `triangles` are given (usually as data links).
#include "core/Component.h"
#include "softbody/MeshSource.h"

namespace soro {

class MeshTopology : public Component, public MeshSource {
public:
    Link<Component> src{this, "src", "MeshLoader or MeshTopology", "Mesh to take positions, tetrahedra and triangles from"};
    Attr<std::vector<Vec3>> position{this, "position", {}, "mm", "Node positions (when no src)"};
    Attr<std::vector<int>> tetrahedra{this, "tetrahedra", {}, "", "Tetrahedra, 4 node indices each (when no src)"};
    Attr<std::vector<int>> triangles{this, "triangles", {}, "", "Triangles, 3 node indices each (when no src)"};

    void init(Scene& scene) override;
    const std::vector<Vec3>& getPositions() const override { return position.get(); }
    const std::vector<fem::Tet>& getTetrahedra() const override { return tets_; }
    const std::vector<std::array<int, 3>>& getTriangles() const override { return triangles_; }

private:
    std::vector<fem::Tet> tets_;
    std::vector<std::array<int, 3>> triangles_;
};

// The mesh of a node: its MeshTopology, else its only mesh loader; nullptr if none. Throws
// SceneError (at `user`) when the node has several candidates.
const MeshSource* findNodeMesh(const Component& user, Scene& scene);
// Same without throwing for several candidates: nullptr, and why in `ambiguity` (else cleared).
const MeshSource* findNodeMesh(const Component& user, Scene& scene, std::string& ambiguity);
// The node's mesh, which must hold tetrahedra; throws SceneError (at `user`) naming what is
// missing: no mesh at all, or a mesh without tetrahedra (a surface mesh, a file cut short).
const MeshSource& findNodeTetrahedra(const Component& user, Scene& scene);

}  // namespace soro
