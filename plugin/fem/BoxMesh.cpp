#include "fem/BoxMesh.h"

#include <Eigen/Geometry>
#include <stdexcept>

namespace soro::fem {

TetMesh makeBoxMesh(const Vec3& size, int nx, int ny, int nz) {
    if (nx < 1 || ny < 1 || nz < 1) throw std::invalid_argument("makeBoxMesh: cell counts must be >= 1");
    TetMesh mesh;
    auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i)
                mesh.points.emplace_back(size.x() * i / nx, size.y() * j / ny, size.z() * k / nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                std::array<int, 8> corners;
                for (int c = 0; c < 8; ++c) corners[c] = id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                addKuhnTetrahedra(corners, mesh);
            }
    return mesh;
}

void addKuhnTetrahedra(const std::array<int, 8>& corners, TetMesh& mesh) {
    // Each tetrahedron is a monotone path 0 -> 7 through the corners, corner c = (bit0: first
    // axis, bit1: second, bit2: third). The six paths are the permutations of the axes.
    const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& perm : axes) {
        int corner = 0;
        Tet t;
        t[0] = corners[corner];
        for (int s = 0; s < 3; ++s) {
            corner |= 1 << perm[s];
            t[s + 1] = corners[corner];
        }
        // Odd permutations of a right-handed hexahedron give negative volume: swap two nodes to orient positively.
        const Vec3& p0 = mesh.points[t[0]];
        double vol = (mesh.points[t[1]] - p0).dot((mesh.points[t[2]] - p0).cross(mesh.points[t[3]] - p0));
        if (vol < 0) std::swap(t[2], t[3]);
        mesh.tetrahedra.push_back(t);
    }
}

}  // namespace soro::fem
