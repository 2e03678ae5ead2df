#pragma once
// The volume of a closed triangulated cavity and its derivatives (issue 19: SurfacePressureConstraint).
//
// For triangles t = (a, b, c) of a closed surface oriented with their normals (b - a) x (c - a)
// pointing out of the enclosed volume (counter-clockwise seen from outside), the divergence theorem
// with the field x / 3 gives
//   V(x)         = 1/6 sum_t x_a . (x_b x x_c)
//   dV/dx_a      = 1/6 sum_{t ∋ a} x_b x x_c             (a, b, c in the triangle's cyclic order)
//   d2V/dx_a dx_b = -1/6 [x_c]_x,  d2V/dx_a dx_c = 1/6 [x_b]_x,  d2V/dx_a dx_a = 0
// ([v]_x u = v x u). V is then independent of the origin and of the triangulation of the surface;
// the gradient is the area-weighted normal per node (a pressure p does the work p dV, so p dV/dx is
// the nodal load of the pressure), and p d2V/dx2 is the follower-load stiffness of the pressure,
// symmetric as a Hessian is.
#include <Eigen/Core>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace soro::fem {

using Triangle = std::array<int, 3>;

// 1/6 sum_t x_a . (x_b x x_c) over the triangles; x holds 3 coordinates per node (mm -> mm^3).
double calcCavityVolume(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x);
// dV/dx, one entry per coordinate of x (mm^2).
Eigen::VectorXd calcCavityVolumeGradient(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x);
// Adds scale * d2V/dx2 (mm) to H (3n x 3n, dense).
void addCavityVolumeHessian(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x, double scale, Eigen::MatrixXd& H);
// The same Hessian block by block: add(a, b, B) for each 3x3 term B of d2V/dx_a dx_b (mm; several
// terms per pair (a, b) add up), for sparse or mapped assembly.
void forEachCavityVolumeHessianBlock(const std::vector<Triangle>& triangles, const Eigen::VectorXd& x,
                                     const std::function<void(int, int, const Eigen::Matrix3d&)>& add);

// Whether the triangles bound a closed, consistently oriented surface: every directed edge (i, j)
// appears once and its reverse (j, i) once. `describe` says what is wrong otherwise: the first open
// edges (used by one triangle only), edges two triangles traverse the same way (their orientations
// disagree), edges of more than two triangles, degenerate triangles (a repeated node).
struct SurfaceCheck {
    bool closed = true;        // no open edge
    bool consistent = true;    // no edge traversed twice the same way, none shared by more than two
    int openEdges = 0, inconsistentEdges = 0, nonManifoldEdges = 0, degenerateTriangles = 0;
    std::string describe;      // empty when closed and consistent
};
SurfaceCheck checkClosedSurface(const std::vector<Triangle>& triangles);

// The boundary of a tetrahedral mesh: the faces of one tetrahedron only, oriented outwards at the
// positions x (the opposite node behind each face), in the order of their sorted nodes.
std::vector<Triangle> calcTetBoundary(const std::vector<std::array<int, 4>>& tetrahedra, const Eigen::VectorXd& x);

}  // namespace soro::fem
