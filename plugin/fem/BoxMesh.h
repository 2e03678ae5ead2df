#pragma once
// A structured tetrahedral mesh of a box, for tests and benchmarks (numerics layer).
#include "fem/ForceField.h"

namespace soro::fem {

struct TetMesh {
    std::vector<Vec3> points;  // mm
    std::vector<Tet> tetrahedra;  // positively oriented: (p1-p0).((p2-p0)x(p3-p0)) > 0
};

// Box [0,size.x] x [0,size.y] x [0,size.z] split into nx*ny*nz hexahedra, each cut into six
// tetrahedra around its main diagonal (Kuhn subdivision: conforming across faces).
// Nodes are numbered i + (nx+1)*(j + (ny+1)*k). Throws std::invalid_argument if a count < 1.
TetMesh makeBoxMesh(const Vec3& size, int nx, int ny, int nz);

// Appends the Kuhn subdivision of one hexahedron with the corner nodes corners[c], c = d0 + 2 d1
// + 4 d2 (d = 0 or 1 along its three local axes): the six monotone paths from corner 0 to corner
// 7, each tetrahedron ordered positively on mesh.points. Each face is cut along the diagonal
// through its lowest corner, so hexahedra whose local axes run the same way along every shared
// face make a conforming mesh (also curved ones, e.g. shells).
void addKuhnTetrahedra(const std::array<int, 8>& corners, TetMesh& mesh);

}  // namespace soro::fem
