#include "fem/Stability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include <stdexcept>
#include <string>

namespace soro::fem {

StabilityReport calcConstrainedStability(const SparseAssembler& K, const Eigen::MatrixXd& H) {
    const int n = K.size();
    if (H.cols() != n)
        throw std::invalid_argument("calcConstrainedStability: rows of " + std::to_string(H.cols()) + " columns for a " +
                                    std::to_string(n) + "-DOF tangent");
    StabilityReport report;
    // neg(K): the signs of D in K = L D L^T (a congruence, so the inertia of K).
    const Eigen::SparseMatrix<double> upper = K.getUpperView();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper> ldlt(upper);
    const double scale = upper.coeffs().cwiseAbs().maxCoeff();
    if (ldlt.info() != Eigen::Success) {
        report.singular = true;
        report.stable = false;
        return report;
    }
    const Eigen::VectorXd D = ldlt.vectorD();
    for (Eigen::Index i = 0; i < D.size(); ++i) {
        if (std::abs(D[i]) <= 1e-13 * scale) report.singular = true;
        if (D[i] < 0) ++report.negativeTangent;
    }
    // pos(S), S = H K^-1 H^T on the free DOFs.
    int positiveS = 0;
    const auto m = H.rows();
    if (m > 0) {
        Eigen::MatrixXd Ht = H.transpose();
        for (int dof : K.getFixedDofs()) Ht.row(dof).setZero();
        const Eigen::MatrixXd S = Ht.transpose() * ldlt.solve(Ht);
        const Eigen::VectorXd values = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (S + S.transpose())).eigenvalues();
        const double largest = values.cwiseAbs().maxCoeff();
        for (Eigen::Index i = 0; i < m; ++i) {
            if (std::abs(values[i]) <= 1e-12 * largest) report.singular = true;
            if (values[i] > 0) ++positiveS;
        }
    }
    report.unstableDirections = std::max(0, report.negativeTangent + positiveS - static_cast<int>(m));
    report.stable = !report.singular && report.unstableDirections == 0;
    return report;
}

}  // namespace soro::fem
