#pragma once
// An independent reference for the SVDs of the constraint tests (JacobiSVD in JacobianAnalysis):
// the singular values of A from the eigenvalues of A A^T or A^T A (the smaller one), decreasing.
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace soro::test {

inline Eigen::VectorXd singularValuesFromEigen(const Eigen::MatrixXd& A) {
    Eigen::MatrixXd G = A.rows() <= A.cols() ? Eigen::MatrixXd(A * A.transpose()) : Eigen::MatrixXd(A.transpose() * A);
    Eigen::VectorXd e = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues();  // increasing
    Eigen::VectorXd s(e.size());
    for (Eigen::Index i = 0; i < e.size(); ++i) s[i] = std::sqrt(std::max(0.0, e[e.size() - 1 - i]));
    return s;
}

}  // namespace soro::test
