#pragma once
// Meshes shared by the benchmarks of fem_bench (bench only): box meshes of a 100 mm cube clamped
// at x = 0 and the SoftRobots Diamond mesh fixed as in the SoftRobots scene.
#include "fem/BoxMesh.h"
#include "mesh/MeshReader.h"

#include <string>
#include <vector>

namespace soro::fem::bench {

struct BenchMesh {
    TetMesh mesh;
    std::vector<int> fixedDofs;  // 3*node + component
};

inline std::vector<int> dofsOf(const std::vector<int>& nodes) {
    std::vector<int> dofs;
    for (int i : nodes)
        for (int c = 0; c < 3; ++c) dofs.push_back(3 * i + c);
    return dofs;
}

// Box of cells^3 hexahedra (6 tets each) over a 100 mm cube, nodes at x = 0 clamped.
inline BenchMesh makeBoxBenchMesh(int cells) {
    BenchMesh b{makeBoxMesh(Vec3(100, 100, 100), cells, cells, cells), {}};
    std::vector<int> clamped;
    for (int i = 0; i < static_cast<int>(b.mesh.points.size()); ++i)
        if (b.mesh.points[i].x() == 0.0) clamped.push_back(i);
    b.fixedDofs = dofsOf(clamped);
    return b;
}

inline std::string diamondPath() { return SORO_SHARED_DIR "/data/softrobots-diamond/diamond.vtk"; }

// The Diamond mesh; fixed nodes inside (-15,-15,-40)-(15,15,10) after the scene transform
// (x, y, z) -> (x, -z, y + 35). Throws soro::mesh::MeshError when the file cannot be read.
inline BenchMesh readDiamondBenchMesh() {
    const mesh::VolumeMesh read = mesh::readMesh(diamondPath());
    BenchMesh b{TetMesh{read.points, read.tetrahedra}, {}};
    std::vector<int> fixed;
    for (int i = 0; i < static_cast<int>(b.mesh.points.size()); ++i) {
        const Vec3& p = b.mesh.points[i];
        const Vec3 q(p.x(), -p.z(), p.y() + 35.0);
        if (q.x() > -15 && q.x() < 15 && q.y() > -15 && q.y() < 15 && q.z() > -40 && q.z() < 10) fixed.push_back(i);
    }
    b.fixedDofs = dofsOf(fixed);
    return b;
}

}  // namespace soro::fem::bench
