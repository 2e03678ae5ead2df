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

}  // namespace soro::fem
