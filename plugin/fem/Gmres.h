#pragma once
// Restarted GMRES with right preconditioning (numerics layer; Saad, "Iterative Methods for Sparse
// Linear Systems", 2nd ed., Alg. 9.5), on operators given as functions: the Newton solves of a
// force without a potential (SOFA's corotational "large" force, whose Jacobian is not symmetric)
// multiply by the exact Jacobian through finite differences of the residual and precondition with
// the factor of the symmetric tangent (Jacobian-free Newton-Krylov; Knoll & Keyes, J. Comput. Phys.
// 193, 2004). (Eigen's GMRES in unsupported/ needs a matrix type for the operator and a
// preconditioner class with an analyze/factorize cycle; neither fits a finite-difference product.)
//
// Solves A u = b from u_0 with u = M^-1 w: the Arnoldi basis V of the Krylov space of A M^-1 on
// r_0 = b - A u_0, the least-squares problem min ||beta e_1 - H y|| by Givens rotations, u =
// u_0 + M^-1 V y; restarted after `restart` vectors. Converged when ||b - A u|| <= tolerance ||b||
// (the Arnoldi estimate, then checked on the true residual at each restart and at the end).
#include <Eigen/Core>

#include <functional>

namespace soro::fem {

using LinearOperator = std::function<void(const Eigen::VectorXd& in, Eigen::VectorXd& out)>;

struct GmresSettings {
    double tolerance = 1e-3;  // relative to ||b||
    int restart = 30;         // Krylov vectors before a restart
    int maxProducts = 120;    // products with A (the FD products cost a residual each)
};

struct GmresResult {
    bool converged = false;
    int products = 0;              // products with A, including the one for r_0 (none from u_0 = 0)
    double relativeResidual = 0;   // ||b - A u|| / ||b|| at the end (true residual)
};

// u holds u_0 on entry (often M^-1 b: the preconditioner's own solution; empty or zero: 0, whose
// residual b costs no product), the solution on return.
// Throws std::invalid_argument on a negative tolerance, restart < 1 or maxProducts < 1.
GmresResult solveGmres(const LinearOperator& A, const LinearOperator& preconditioner, const Eigen::VectorXd& b, Eigen::VectorXd& u,
                       const GmresSettings& settings);

}  // namespace soro::fem
