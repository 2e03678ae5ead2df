#pragma once
// Reads a volume or surface mesh (Gmsh .msh 2.2/4.1, VTK legacy .vtk, VTK XML .vtu, STL, OBJ,
// PLY; the format is detected from the content) and transforms it as SOFA's loaders do: scale,
// then rotate about x, then y, then z (degrees), then translate. Also accepted under SOFA's names
// MeshVTKLoader, MeshGmshLoader, MeshSTLLoader and MeshOBJLoader. Validation at load time: inverted
// tetrahedra (an error unless reorient="true"), degenerate ones, non-finite coordinates, indices
// out of range, truncated files (docs/meshes.md).
#include "core/Component.h"
#include "softbody/MeshSource.h"

namespace soro {

class MeshLoader : public Component, public MeshSource {
public:
    Attr<std::string> filename{this, "filename", "", "", "Mesh file, relative to the scene file", Check().required()};
    Attr<Vec3> translation{this, "translation", Vec3::Zero(), "mm", "Translation, applied last"};
    Attr<Vec3> rotation{this, "rotation", Vec3::Zero(), "deg", "Rotations about x, then y, then z, applied after scaling"};
    Attr<double> scale{this, "scale", 1.0, "", "Uniform scale factor, applied first", Check().positive()};
    Attr<Vec3> scale3d{this, "scale3d", Vec3(1, 1, 1), "", "Scale factor per axis (multiplies `scale`)"};
    Attr<bool> reorient{this, "reorient", false, "", "Fix inverted tetrahedra by swapping two nodes instead of failing"};
    Attr<std::vector<Vec3>> position{this, "position", {}, "mm", "Node positions after the transform", Check().output()};
    Attr<std::vector<int>> tetrahedra{this, "tetrahedra", {}, "", "Tetrahedra, 4 node indices each", Check().output()};
    Attr<std::vector<int>> triangles{this, "triangles", {}, "", "Triangles, 3 node indices each", Check().output()};

    void init(Scene& scene) override;

    const std::vector<Vec3>& getPositions() const override { return position.get(); }
    const std::vector<fem::Tet>& getTetrahedra() const override { return tets_; }
    const std::vector<std::array<int, 3>>& getTriangles() const override { return triangles_; }
    // The file as resolved against the scene file's folder.
    std::string getResolvedPath() const;

private:
    std::vector<fem::Tet> tets_;
    std::vector<std::array<int, 3>> triangles_;
};

}  // namespace soro
