#pragma once
// The compliance of a soft body in constraint space (numerics layer), step 3 of the quasi-static
// step (design notes), Eq. 4-5 of the seed paper. With A the factored operator (K for a static
// body, M/h^2 + D/h + K for a dynamic one; 3n x 3n, mN/mm), H_a (m x 3n) the actuator rows and
// H_e (e x 3n) the effector rows:
//
//   Y = A^-1 H_a^T (3n x m, mm/mN),   W_aa = H_a Y (m x m),   W_ea = H_e Y (e x m)   (mm/mN)
//
// With a residual r (3n, mN) the same solve gives the Newton correction z = A^-1 r (mm), and
// delta_free = delta(x) + H z is the constraint value linearized at x + z.
// With the cables' geometric stiffness lambda d2L/dx2 = J^T G J in factored form (J: p x 3n,
// G: p x p symmetric, p = 3 x cable points; quasi-static Newton), every solve is with
// K + J^T G J, applied by Woodbury on the one factor of K:
//   (K + J^T G J)^-1 B = K^-1 B - K^-1 J^T (I + G J K^-1 J^T)^-1 G J K^-1 B.
// All right-hand sides (m + 1 + p columns) go in one multi-column solve.
//
// Point compliance (factor reuse, fast mode): every row is h J_P with h on the P constraint
// points (m x 3P and e x 3P, changing with x) and J_P the fixed map from the body DOFs to those
// points (3P x 3n: barycentric, or the identity on body nodes). With a factor of A held,
//   Z = A^-1 J_P^T (3n x 3P),   C = J_P Z (3P x 3P, symmetric),
//   W_aa = h_a C h_a^T,  W_ea = h_e C h_a^T,  Y dlambda = Z (h_a^T dlambda)
// equal H A^-1 H^T and A^-1 H_a^T dlambda with that factor: one 3P-column solve per
// factorization, none per sample.
//
// Throws std::invalid_argument on sizes that do not match; what CholmodSolver::solve throws.
#include "fem/CholmodSolver.h"

#include <Eigen/Core>
#include <Eigen/LU>

namespace soro::fem {

struct Compliance {
    Eigen::MatrixXd Y;    // A^-1 H_a^T (3n x m)
    Eigen::MatrixXd Waa;  // m x m
    Eigen::MatrixXd Wea;  // e x m
    Eigen::VectorXd z;    // A^-1 r (3n), empty without a residual
    // The Woodbury pieces (with J rows): K^-1 J^T, G J and the LU of I + G J K^-1 J^T, so that
    // solve() applies the same (K + J^T G J)^-1 to further vectors.
    Eigen::MatrixXd J, KinvJt, GJ;
    Eigen::PartialPivLU<Eigen::MatrixXd> capacitance;
    // (K + J^T G J)^-1 b with the factor of K that calcCompliance used (b: 3n).
    Eigen::VectorXd solve(CholmodSolver& factor, const Eigen::VectorXd& b) const;
};

// Y, W_aa, W_ea and z with the factor of A (of K + J^T G J when J has rows). residual: r, or
// nullptr; J and G: empty (0 rows) for none.
Compliance calcCompliance(CholmodSolver& factor, const Eigen::MatrixXd& Ha, const Eigen::MatrixXd& He,
                          const Eigen::VectorXd* residual = nullptr, const Eigen::MatrixXd& J = Eigen::MatrixXd(),
                          const Eigen::MatrixXd& G = Eigen::MatrixXd());

// The compliance of a factor on P constraint points: Z = A^-1 J_P^T and C = J_P Z, symmetrized
// to round-off (Jt = J_P^T, 3n x 3P).
struct PointCompliance {
    Eigen::MatrixXd Z;  // 3n x 3P
    Eigen::MatrixXd C;  // 3P x 3P
};
PointCompliance calcPointCompliance(CholmodSolver& factor, const Eigen::MatrixXd& Jt);

// W_aa = h_a C h_a^T and W_ea = h_e C h_a^T from a point compliance C and the point rows h_a
// (m x 3P) and h_e (e x 3P).
void calcPointW(const Eigen::MatrixXd& C, const Eigen::MatrixXd& ha, const Eigen::MatrixXd& he, Eigen::MatrixXd& Waa,
                Eigen::MatrixXd& Wea);

// ||A - B||_F / ||B||_F: how far A is from B (not finite when B is zero).
double relativeDifference(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

}  // namespace soro::fem
