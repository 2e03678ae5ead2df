#include "fem/PseudoInverse.h"

#include <Eigen/SVD>

#include <stdexcept>

namespace soro::fem {

Eigen::MatrixXd calcPseudoInverse(const Eigen::MatrixXd& A, double rankTolerance) {
    if (!(rankTolerance >= 0)) throw std::invalid_argument("calcPseudoInverse: rankTolerance must be >= 0");
    if (A.size() == 0) return Eigen::MatrixXd::Zero(A.cols(), A.rows());
    // A = U S V^T; A^+ = V S^+ U^T with the singular values above the relative cutoff inverted.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& s = svd.singularValues();
    const double cutoff = rankTolerance * s[0];
    Eigen::VectorXd inverse = Eigen::VectorXd::Zero(s.size());
    for (Eigen::Index i = 0; i < s.size(); ++i)
        if (s[i] > cutoff) inverse[i] = 1.0 / s[i];
    return svd.matrixV() * inverse.asDiagonal() * svd.matrixU().transpose();
}

}  // namespace soro::fem
