#pragma once
// Stability of a quasi-static equilibrium held by bilateral constraints (numerics layer, no Simbody).
//
// An equilibrium x* of a soft body whose motions dx keep m constraint rows H (m x 3n: the
// displacement-driven cables whose tension lies between its bounds, so that their length is held)
// is stable when the tangent K (symmetric, 3n x 3n, fixed DOFs projected out) is positive definite
// on those motions:
//   Z^T K Z > 0,   Z a basis of {dx : H dx = 0, dx = 0 on the fixed DOFs}.
// Computed without Z from inertias (Gould 1985: Z^T K Z > 0 <=> the KKT matrix [K H^T; H 0] has
// exactly m negative and no zero eigenvalues; Haynsworth: inertia [K H^T; H 0] = inertia K +
// inertia(-S), S = H K^-1 H^T, for K nonsingular):
//   unstable directions u = neg(K) + pos(S) - m,   stable <=> u = 0,
// with neg(K) the number of negative pivots of K = L D L^T (Sylvester's law of inertia: a
// simplicial LDL^T without pivoting, fill-reducing ordering) and pos(S) from the eigenvalues of the
// m x m matrix S. A held cable removes an unstable direction when it runs along it (S then has a
// negative eigenvalue). Cost: one sparse LDL^T of K and m solves.
//
// A low-rank symmetric term may be added to K: K' = K + U diag(d) U^T (the cables' geometric
// stiffness lambda d2L/dx2 = J^T G J, G = V diag(d) V^T, U = J^T V: stabilizing for a taut cable,
// d > 0, destabilizing for a pushing one). With the r columns of nonzero d and s = sign(d),
// scaling U to U |d|^1/2, the inertia of [K U; U^T -S^-1] taken both ways gives
//   neg(K') = neg(K) + neg(-S^-1 - U^T K^-1 U) - #(s > 0),
// and S' = H K'^-1 H^T by Woodbury, K'^-1 = K^-1 - K^-1 U (S^-1 + U^T K^-1 U)^-1 U^T K^-1.
#include "fem/SparseAssembler.h"

#include <Eigen/Core>

namespace soro::fem {

struct StabilityReport {
    bool stable = true;
    int unstableDirections = 0;   // u above (0 when stable)
    int negativeTangent = 0;      // neg(K) on the free DOFs, before the constraints
    bool singular = false;        // K or S singular to round-off: neutral, not decided (stable stays false)
};

// K: the assembled tangent (upper triangle, fixed DOFs with a unit diagonal, SparseAssembler.h);
// H: m x 3n constraint rows (their entries on fixed DOFs are ignored). Throws std::invalid_argument
// on a size mismatch (also of U and d).
// U (3n x r) and d (r) give the low-rank term above (none when U has no column).
StabilityReport calcConstrainedStability(const SparseAssembler& K, const Eigen::MatrixXd& H,
                                         const Eigen::MatrixXd& U = Eigen::MatrixXd(), const Eigen::VectorXd& d = Eigen::VectorXd());

}  // namespace soro::fem
