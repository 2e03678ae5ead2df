#include "fem/Compliance.h"

#include <Eigen/LU>

#include <stdexcept>
#include <string>

namespace soro::fem {

Compliance calcCompliance(CholmodSolver& factor, const Eigen::MatrixXd& Ha, const Eigen::MatrixXd& He,
                          const Eigen::VectorXd* residual, const Eigen::MatrixXd& J, const Eigen::MatrixXd& G) {
    const Eigen::Index n = Ha.cols(), m = Ha.rows(), p = J.rows();
    if (He.cols() != n || (residual && residual->size() != n) || (p > 0 && (J.cols() != n || G.rows() != p || G.cols() != p)))
        throw std::invalid_argument("calcCompliance: sizes do not match (H_a " + std::to_string(m) + " x " + std::to_string(n) +
                                    ", H_e " + std::to_string(He.rows()) + " x " + std::to_string(He.cols()) + ", J " +
                                    std::to_string(p) + " x " + std::to_string(J.cols()) + ")");
    // One multi-column solve: [H_a^T, r, J^T].
    Eigen::MatrixXd rhs(n, m + (residual ? 1 : 0) + p);
    rhs.leftCols(m) = Ha.transpose();
    if (residual) rhs.col(m) = *residual;
    if (p > 0) rhs.rightCols(p) = J.transpose();
    Eigen::MatrixXd solved = rhs.cols() > 0 ? factor.solve(rhs) : rhs;
    // The geometric stiffness by Woodbury: B -= K^-1 J^T (I + G J K^-1 J^T)^-1 G J B.
    Compliance c;
    if (p > 0) {
        c.J = J;
        c.KinvJt = solved.rightCols(p);
        c.GJ = G * J;
        c.capacitance.compute(Eigen::MatrixXd::Identity(p, p) + c.GJ * c.KinvJt);
        Eigen::MatrixXd B = solved.leftCols(solved.cols() - p);
        solved.leftCols(B.cols()) = B - c.KinvJt * c.capacitance.solve(c.GJ * B);
    }
    // W_aa and W_ea from Y.
    c.Y = solved.leftCols(m);
    c.Waa = Ha * c.Y;
    // Symmetric in exact arithmetic (H K^-1 H^T, the Woodbury term too); near a limit point, where K
    // is nearly singular, round-off alone made it fail the QP's symmetry check (1e-8 relative).
    c.Waa = 0.5 * (c.Waa + c.Waa.transpose()).eval();
    c.Wea = He * c.Y;
    if (residual) c.z = solved.col(m);
    return c;
}

Eigen::VectorXd Compliance::solve(CholmodSolver& factor, const Eigen::VectorXd& b) const {
    Eigen::VectorXd y = factor.solve(b);
    if (KinvJt.cols() > 0) y -= KinvJt * capacitance.solve(GJ * y);
    return y;
}

PointCompliance calcPointCompliance(CholmodSolver& factor, const Eigen::MatrixXd& Jt) {
    PointCompliance p;
    p.Z = factor.solve(Jt);
    p.C = Jt.transpose() * p.Z;
    p.C = 0.5 * (p.C + p.C.transpose()).eval();  // symmetric to round-off
    return p;
}

void calcPointW(const Eigen::MatrixXd& C, const Eigen::MatrixXd& ha, const Eigen::MatrixXd& he, Eigen::MatrixXd& Waa,
                Eigen::MatrixXd& Wea) {
    if (C.rows() != C.cols() || ha.cols() != C.rows() || he.cols() != C.rows())
        throw std::invalid_argument("calcPointW: point rows of " + std::to_string(ha.cols()) + " and " + std::to_string(he.cols()) +
                                    " columns for a point compliance of " + std::to_string(C.rows()) + " x " + std::to_string(C.cols()));
    const Eigen::MatrixXd ChaT = C * ha.transpose();
    Waa = ha * ChaT;
    Wea = he * ChaT;
}

double relativeDifference(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).norm() / B.norm(); }

}  // namespace soro::fem
