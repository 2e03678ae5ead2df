#pragma once
// Mesh readers of soro (numerics layer: no Simbody header, built with NDEBUG).
//
// readMesh() loads a volume or surface mesh whose format is recognised from the file CONTENT,
// never from its extension (the SoftRobots Diamond mesh is a VTK XML file named diamond.vtk):
//   Gmsh .msh 2.2 and 4.1 (ASCII and binary), VTK legacy (ASCII and BINARY; UNSTRUCTURED_GRID and
//   POLYDATA), VTK XML UnstructuredGrid .vtu (ascii, base64, zlib-compressed, appended), and the
//   surface formats STL (through assimp), OBJ and PLY (ASCII and binary; soro's own readers).
//   See docs/meshes.md.
// Tetrahedra (4 nodes) and triangles (3 nodes) are kept; every other cell is dropped and counted.
// Every error is a MeshError whose message starts with "<path>: " or "<path>:<line>: ".
#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace soro::mesh {

struct VolumeMesh {
    std::vector<Eigen::Vector3d> points;         // file order, mm
    std::vector<std::array<int, 4>> tetrahedra;  // 0-based indices into points, file order
    std::vector<std::array<int, 3>> triangles;   // surface triangles found in the file (may be empty)
    std::string format;                          // e.g. "gmsh-2.2-ascii", "vtu-base64-zlib", "stl"
    int droppedCells = 0;                        // cells that are neither tetrahedra nor triangles
    std::string droppedSummary;                  // e.g. "12 hexahedra, 3 lines" ("" if none)
};

// A mesh file that cannot be read or fails validation. what() is "<path>: <message>" or
// "<path>:<line>: <message>" for ASCII content, naming the element or line where known.
class MeshError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads the mesh at `path`. Checks the structure (counts, truncation, numbers, node references);
// geometry is checked by validateMesh(). Throws MeshError.
VolumeMesh readMesh(const std::string& path);
// The same for bytes already in memory (`path` only names them in messages).
VolumeMesh readMeshContent(std::string_view content, const std::string& path);

struct ValidationReport {
    int reoriented = 0;  // inverted tetrahedra fixed by swapping their last two nodes
};

// Checks every point is finite and every tetrahedron: indices in range, signed volume
//   V = (p1-p0).((p2-p0)x(p3-p0)) / 6   (mm^3)
// not degenerate (|V| <= 1e-12 L^3, L the longest edge: always an error) and not inverted
// (V < 0: an error unless `reorient`, then nodes 2 and 3 are swapped and counted).
// Messages name `path`, the 0-based element index and its nodes. Throws MeshError.
ValidationReport validateMesh(VolumeMesh& mesh, const std::string& path, bool reorient);

// SOFA loader convention: p' = Rz(rz) Ry(ry) Rx(rx) (scale .* p) + translation, that is scale,
// then rotate about the fixed x, y and z axes in that order (degrees), then translate.
void transformPoints(std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& scale,
                     const Eigen::Vector3d& rotationDeg, const Eigen::Vector3d& translation);

}  // namespace soro::mesh
