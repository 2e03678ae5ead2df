#pragma once
// The minimum-norm pseudo-inverse (numerics layer), the one used by the Jacobian analysis
// (J = W_ea W_aa^+, Eq. 12 of the seed paper) and by the controllers (W_ea^+, J^+, Eq. 15-23).
//
//   A = U S V^T (Eigen::JacobiSVD, thin),   A^+ = V S^+ U^T,   S^+_ii = 1/s_i if s_i > tol s_max, else 0
//
// A^+ x is the least-squares solution of A y = x of least norm; the singular values at or below
// rankTolerance x the largest one are dropped, so a rank-deficient A gives a finite A^+. For a
// full-row-rank e x m A (m >= e) it equals A^T (A A^T)^-1 (Sec. II.B); for an SPD A, A^-1. It
// satisfies the Moore-Penrose identities A A^+ A = A, A^+ A A^+ = A^+, (A A^+)^T = A A^+,
// (A^+ A)^T = A^+ A (on the kept singular values). An empty A (no rows or no columns) gives the
// zero cols x rows matrix. Throws std::invalid_argument when rankTolerance < 0 or is NaN.
#include <Eigen/Core>

namespace soro::fem {

Eigen::MatrixXd calcPseudoInverse(const Eigen::MatrixXd& A, double rankTolerance = 1e-9);

}  // namespace soro::fem
