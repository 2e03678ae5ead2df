#include "io/GridMesh.h"

#include "core/Scene.h"
#include "fem/BoxMesh.h"
#include "mesh/MeshReader.h"

namespace soro {

namespace {

// The boundary of the grid: on each of the six box faces, every cell face split along the
// diagonal from its lowest to its highest corner (the split of the Kuhn tetrahedra), oriented
// outwards (counter-clockwise seen from outside).
std::vector<std::array<int, 3>> boundaryTriangles(const std::array<int, 3>& cells) {
    std::vector<std::array<int, 3>> triangles;
    auto id = [&](const std::array<int, 3>& g) { return g[0] + (cells[0] + 1) * (g[1] + (cells[1] + 1) * g[2]); };
    for (int axis = 0; axis < 3; ++axis) {
        // (u, v, axis) is a right-handed cyclic permutation, so (u x v) points along +axis.
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int side = 0; side < 2; ++side)
            for (int cu = 0; cu < cells[u]; ++cu)
                for (int cv = 0; cv < cells[v]; ++cv) {
                    auto corner = [&](int du, int dv) {
                        std::array<int, 3> g{};
                        g[axis] = side * cells[axis];
                        g[u] = cu + du;
                        g[v] = cv + dv;
                        return id(g);
                    };
                    const int c00 = corner(0, 0), c10 = corner(1, 0), c11 = corner(1, 1), c01 = corner(0, 1);
                    // (c00, c10, c11) turns from u to v: normal +axis; reversed on the low side.
                    if (side == 1) {
                        triangles.push_back({c00, c10, c11});
                        triangles.push_back({c00, c11, c01});
                    } else {
                        triangles.push_back({c00, c11, c10});
                        triangles.push_back({c00, c01, c11});
                    }
                }
    }
    return triangles;
}

}  // namespace

void GridMesh::init(Scene&) {
    // The box: a positive extent on every axis.
    const Vec3 size = max.get() - min.get();
    const char* axes = "xyz";
    for (int a = 0; a < 3; ++a)
        if (!(size[a] > 0))
            fail(max, std::string("expected max > min on every axis, got ") + axes[a] + ": max " + formatValue(max.get()[a]) +
                          " <= min " + formatValue(min.get()[a]) + " mm");
    // The size, checked before anything is allocated (n >= 1 is checked when parsed).
    const std::array<int, 3> cells{n.get()[0], n.get()[1], n.get()[2]};
    const long long count = 6LL * cells[0] * cells[1] * cells[2];
    if (count > kMaxTetrahedra)
        fail(n, "the grid would have " + std::to_string(count) + " tetrahedra (6 per cell), more than the limit of " +
                    std::to_string(kMaxTetrahedra));
    // Generate at the origin, move to min, then the loader transform.
    fem::TetMesh mesh = fem::makeBoxMesh(size, cells[0], cells[1], cells[2]);
    for (Vec3& p : mesh.points) p += min.get();
    mesh::transformPoints(mesh.points, Vec3::Ones(), rotation.get(), translation.get());
    tets_ = std::move(mesh.tetrahedra);
    triangles_ = boundaryTriangles(cells);
    position.set(std::move(mesh.points));
    tetrahedra.set(flattenTetrahedra(tets_));
    triangles.set(flattenTriangles(triangles_));
}

}  // namespace soro
