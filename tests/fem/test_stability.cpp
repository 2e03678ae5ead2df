// calcConstrainedStability (fem/Stability.h) against a second method: the eigenvalues of the
// reduced tangent Z^T K Z, Z an orthonormal basis of {dx : H dx = 0, fixed DOFs 0} from a dense
// SVD, on random symmetric tangents (positive definite, indefinite, made stable by their
// constraints or not) with the sparsity of a tetrahedral mesh, with and without a low-rank term of
// mixed signs (as the cables' geometric stiffness adds).
#include "fem/BoxMesh.h"
#include "fem/Stability.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <random>

namespace soro::fem::test {
namespace {

// Unstable directions by the reduced tangent, or -1 where it is singular to round-off.
int reducedUnstableDirections(const Eigen::MatrixXd& K, const Eigen::MatrixXd& H, const std::vector<int>& fixed) {
    const Eigen::Index n = K.rows();
    Eigen::MatrixXd C(H.rows() + static_cast<Eigen::Index>(fixed.size()), n);
    C.topRows(H.rows()) = H;
    for (size_t k = 0; k < fixed.size(); ++k) C.row(H.rows() + static_cast<Eigen::Index>(k)) = Eigen::VectorXd::Unit(n, fixed[k]).transpose();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullV);
    const Eigen::Index rank = svd.rank();
    const Eigen::MatrixXd Z = svd.matrixV().rightCols(n - rank);
    const Eigen::VectorXd values = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Z.transpose() * K * Z).eigenvalues();
    int negative = 0;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        if (std::abs(values[i]) < 1e-9 * values.cwiseAbs().maxCoeff()) return -1;
        negative += values[i] < 0;
    }
    return negative;
}

TEST(Stability, InertiaCountEqualsTheReducedTangentsNegativeEigenvalues) {
    const TetMesh mesh = makeBoxMesh(Vec3(2, 1, 1), 2, 1, 1);
    const int nodes = static_cast<int>(mesh.points.size()), n = 3 * nodes;
    const std::vector<int> fixed = {0, 1, 2, 5};
    std::mt19937 rng(11);
    std::normal_distribution<double> g;
    int stable = 0, unstable = 0, stabilisedByConstraints = 0, withLowRank = 0;
    for (int trial = 0; trial < 120; ++trial) {
        // Random symmetric element blocks, shifted so that K ranges from definite to indefinite.
        SparseAssembler K(nodes, mesh.tetrahedra, fixed);
        const double shift = -0.6 + 0.02 * trial;
        for (const Tet& t : mesh.tetrahedra) {
            Mat12 B;
            for (int i = 0; i < 12; ++i)
                for (int j = 0; j < 12; ++j) B(i, j) = g(rng);
            Mat12 Ke = B * B.transpose() / 12.0 + shift * Mat12::Identity();
            K.addElementMatrix(t, Ke);
        }
        const int m = trial % 4;
        Eigen::MatrixXd H(m, n);
        for (int r = 0; r < m; ++r)
            for (int c = 0; c < n; ++c) H(r, c) = g(rng);
        // Every other trial, a low-rank term U diag(d) U^T of mixed signs (a geometric stiffness).
        const int r = trial % 2 ? 3 : 0;
        Eigen::MatrixXd U(n, r);
        Eigen::VectorXd d(r);
        for (int j = 0; j < r; ++j) {
            for (int i = 0; i < n; ++i) U(i, j) = g(rng) / 3;
            d[j] = j == 1 ? -0.5 : 1.5 * (j + 1);
        }
        Eigen::MatrixXd dense = Eigen::MatrixXd(K.getUpperView()).selfadjointView<Eigen::Upper>();
        Eigen::MatrixXd lowRank = U * d.asDiagonal() * U.transpose();
        for (int dof : K.getFixedDofs()) {
            lowRank.row(dof).setZero();
            lowRank.col(dof).setZero();
        }
        dense += lowRank;
        const int reference = reducedUnstableDirections(dense, H, K.getFixedDofs());
        const StabilityReport report = calcConstrainedStability(K, H, U, d);
        if (reference < 0) continue;  // singular to round-off: not decided by either method
        ASSERT_FALSE(report.singular) << trial;
        EXPECT_EQ(report.unstableDirections, reference) << "trial " << trial << " (m = " << m << ", neg(K) = " << report.negativeTangent << ")";
        EXPECT_EQ(report.stable, reference == 0) << trial;
        stable += reference == 0;
        unstable += reference > 0;
        stabilisedByConstraints += reference < report.negativeTangent;
        withLowRank += r > 0;
    }
    // The trials cover every case.
    EXPECT_GT(stable, 5);
    EXPECT_GT(unstable, 5);
    EXPECT_GT(stabilisedByConstraints, 2);
    EXPECT_GT(withLowRank, 40);
}

TEST(Stability, RejectsRowsOfTheWrongSize) {
    const TetMesh mesh = makeBoxMesh(Vec3(1, 1, 1), 1, 1, 1);
    SparseAssembler K(static_cast<int>(mesh.points.size()), mesh.tetrahedra);
    EXPECT_THROW(calcConstrainedStability(K, Eigen::MatrixXd::Zero(1, 5)), std::invalid_argument);
}

}  // namespace
}  // namespace soro::fem::test
