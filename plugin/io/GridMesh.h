#pragma once
// A generated tetrahedral mesh of a box, usable wherever a MeshLoader is (`src="@grid"`,
// `position="@grid.position"`): the box [min, max] (mm) split into n = (nx, ny, nz) hexahedral cells,
// each cut into six tetrahedra around its main diagonal (Kuhn subdivision, fem/BoxMesh.h:
// conforming, every tetrahedron positively oriented). Then rotated and translated as MeshLoader does
// (rotations about x, then y, then z, in degrees, then the translation; mesh::transformPoints).
//
// Nodes: (nx+1)(ny+1)(nz+1), numbered i + (nx+1)(j + (ny+1)k) for the grid point
//   min + ((max-min).x i/nx, (max-min).y j/ny, (max-min).z k/nz)   (before the transform);
// tetrahedra: 6 nx ny nz, each of volume V_box / (6 nx ny nz); triangles: the boundary faces,
// two per boundary cell face, split as the tetrahedra are and oriented outwards.
// Scene errors (at the attribute): min >= max on an axis; a cell count < 1 (at parse time);
// more than kMaxTetrahedra tetrahedra.
#include "core/Component.h"
#include "softbody/MeshSource.h"

namespace soro {

class GridMesh : public Component, public MeshSource {
public:
    static constexpr long long kMaxTetrahedra = 5000000;

    Attr<Vec3> min{this, "min", Vec3::Zero(), "mm", "Lowest corner of the box (before rotation and translation)"};
    Attr<Vec3> max{this, "max", Vec3::Zero(), "mm", "Highest corner of the box; max > min on every axis", Check().required()};
    Attr<std::vector<int>> n{this, "n", {}, "", "Cells along x, y and z (each >= 1; 6 tetrahedra per cell)", Check().required().count({3}).atLeast(1)};
    Attr<Vec3> translation{this, "translation", Vec3::Zero(), "mm", "Translation, applied last"};
    Attr<Vec3> rotation{this, "rotation", Vec3::Zero(), "deg", "Rotations about x, then y, then z, applied before the translation"};
    Attr<std::vector<Vec3>> position{this, "position", {}, "mm", "Node positions after the transform", Check().output()};
    Attr<std::vector<int>> tetrahedra{this, "tetrahedra", {}, "", "Tetrahedra, 4 node indices each", Check().output()};
    Attr<std::vector<int>> triangles{this, "triangles", {}, "", "Boundary triangles, 3 node indices each, oriented outwards", Check().output()};

    void init(Scene& scene) override;

    const std::vector<Vec3>& getPositions() const override { return position.get(); }
    const std::vector<fem::Tet>& getTetrahedra() const override { return tets_; }
    const std::vector<std::array<int, 3>>& getTriangles() const override { return triangles_; }

private:
    std::vector<fem::Tet> tets_;
    std::vector<std::array<int, 3>> triangles_;
};

}  // namespace soro
