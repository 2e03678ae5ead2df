#pragma once
// Helpers for soft-body scene tests: write a tetrahedral mesh (a structured box mesh, or any
// other) as a VTK legacy file.
#include "fem/BoxMesh.h"

#include <fstream>
#include <string>

namespace soro::test {

inline void writeTetVtk(const std::string& path, const fem::TetMesh& mesh, const std::string& title = "box") {
    std::ofstream out(path);
    out.precision(17);
    out << "# vtk DataFile Version 3.0\n" << title << "\nASCII\nDATASET UNSTRUCTURED_GRID\n";
    out << "POINTS " << mesh.points.size() << " double\n";
    for (const auto& p : mesh.points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
    out << "CELLS " << mesh.tetrahedra.size() << " " << 5 * mesh.tetrahedra.size() << "\n";
    for (const auto& t : mesh.tetrahedra) out << "4 " << t[0] << " " << t[1] << " " << t[2] << " " << t[3] << "\n";
    out << "CELL_TYPES " << mesh.tetrahedra.size() << "\n";
    for (size_t i = 0; i < mesh.tetrahedra.size(); ++i) out << "10\n";
}

inline void writeBoxVtk(const std::string& path, const fem::Vec3& size, int nx, int ny, int nz) {
    writeTetVtk(path, fem::makeBoxMesh(size, nx, ny, nz));
}

}  // namespace soro::test
