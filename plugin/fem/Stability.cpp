#include "fem/Stability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>

#include <stdexcept>
#include <string>

namespace soro::fem {

namespace {

// Eigenvalue signs of a symmetric matrix: negatives and positives; `singular` set where one is
// zero to round-off (relative to `scale`, or to the largest eigenvalue when scale is 0).
void countSigns(const Eigen::MatrixXd& A, double scale, int& negative, int& positive, bool& singular) {
    negative = positive = 0;
    if (A.rows() == 0) return;
    const Eigen::VectorXd values = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (A + A.transpose())).eigenvalues();
    const double reference = scale > 0 ? scale : values.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        if (std::abs(values[i]) <= 1e-12 * reference) singular = true;
        negative += values[i] < 0;
        positive += values[i] > 0;
    }
}

}  // namespace

StabilityReport calcConstrainedStability(const SparseAssembler& K, const Eigen::MatrixXd& H, const Eigen::MatrixXd& U,
                                         const Eigen::VectorXd& d) {
    const int n = K.size();
    if (H.rows() > 0 && H.cols() != n)
        throw std::invalid_argument("calcConstrainedStability: rows of " + std::to_string(H.cols()) + " columns for a " +
                                    std::to_string(n) + "-DOF tangent");
    if (U.cols() > 0 && (U.rows() != n || d.size() != U.cols()))
        throw std::invalid_argument("calcConstrainedStability: a low-rank term of " + std::to_string(U.rows()) + " x " +
                                    std::to_string(U.cols()) + " with " + std::to_string(d.size()) + " values for a " +
                                    std::to_string(n) + "-DOF tangent");
    StabilityReport report;
    // neg(K): the signs of D in K = L D L^T (a congruence, so the inertia of K).
    const Eigen::SparseMatrix<double> upper = K.getUpperView();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper> ldlt(upper);
    if (ldlt.info() != Eigen::Success) {
        report.singular = true;
        report.stable = false;
        return report;
    }
    const double scale = upper.coeffs().cwiseAbs().maxCoeff();
    const Eigen::VectorXd D = ldlt.vectorD();
    for (Eigen::Index i = 0; i < D.size(); ++i) {
        if (std::abs(D[i]) <= 1e-13 * scale) report.singular = true;
        if (D[i] < 0) ++report.negativeTangent;
    }
    // Vectors on the free DOFs only.
    const auto freeOnly = [&](Eigen::MatrixXd M) {
        for (int dof : K.getFixedDofs()) M.row(dof).setZero();
        return M;
    };
    // The low-rank term: its nonzero columns, scaled by |d|^1/2, with their signs.
    const auto nonzero = static_cast<Eigen::Index>((d.array() != 0).count());
    Eigen::MatrixXd Us(n, nonzero);
    Eigen::VectorXd signs(nonzero);
    for (Eigen::Index j = 0, c = 0; j < U.cols(); ++j) {
        if (d[j] == 0) continue;
        Us.col(c) = std::sqrt(std::abs(d[j])) * U.col(j);
        signs[c++] = d[j] > 0 ? 1.0 : -1.0;
    }
    const Eigen::Index r = Us.cols();
    Eigen::MatrixXd KinvU, C;  // K^-1 U and C = S^-1 + U^T K^-1 U (S^-1 = S)
    if (r > 0) {
        Us = freeOnly(Us);
        KinvU = ldlt.solve(Us);
        C = Us.transpose() * KinvU;
        C.diagonal() += signs;
        // neg(K') = neg(K) + neg(-C) - #(s > 0) = neg(K) + pos(C) - #(s > 0)
        int negC = 0, posC = 0;
        countSigns(C, 0, negC, posC, report.singular);
        report.negativeTangent += posC - static_cast<int>((signs.array() > 0).count());
    }
    // pos(S'), S' = H K'^-1 H^T on the free DOFs.
    int negativeS = 0, positiveS = 0;
    const auto m = H.rows();
    if (m > 0) {
        const Eigen::MatrixXd Ht = freeOnly(H.transpose());
        const Eigen::MatrixXd KinvHt = ldlt.solve(Ht);
        Eigen::MatrixXd S = Ht.transpose() * KinvHt;
        if (r > 0) {
            const Eigen::MatrixXd UtKinvHt = Us.transpose() * KinvHt;
            S -= UtKinvHt.transpose() * Eigen::FullPivLU<Eigen::MatrixXd>(C).solve(UtKinvHt);
        }
        countSigns(S, 0, negativeS, positiveS, report.singular);
    }
    report.unstableDirections = std::max(0, report.negativeTangent + positiveS - static_cast<int>(m));
    report.stable = !report.singular && report.unstableDirections == 0;
    return report;
}

}  // namespace soro::fem
