// Newton on the exact Jacobian of forces without a symmetric tangent (fem/Gmres.h,
// ForceField::addForceDerivative, iterateNewton's Krylov directions), against independent
// references: a dense LU solve for GMRES, central finite differences of the force for the
// directional derivatives.
#include "DerivativeCheck.h"
#include "Models.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/Gmres.h"
#include "fem/TetForceField.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>
#include <random>

namespace soro::fem::test {
namespace {

using Co = CorotationalTetrahedronFEM;

// A nonsymmetric, nonsingular test matrix: a symmetric positive definite part plus a skew part.
struct NonsymmetricSystem {
    Eigen::MatrixXd A, S;  // A = S + N, S its symmetric part
    Eigen::VectorXd b;
    explicit NonsymmetricSystem(int n, double skew) {
        std::mt19937 rng(5);
        std::normal_distribution<double> normal;
        Eigen::MatrixXd B(n, n), C(n, n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                B(i, j) = normal(rng);
                C(i, j) = normal(rng);
            }
        S = B * B.transpose() / n + Eigen::MatrixXd::Identity(n, n);
        A = S + skew * (C - C.transpose()) / std::sqrt(double(n));
        b.resize(n);
        for (int i = 0; i < n; ++i) b[i] = normal(rng);
    }
};

TEST(Gmres, SolvesANonsymmetricSystemLikeADenseLU) {
    const NonsymmetricSystem sys(60, 0.5);
    const Eigen::VectorXd exact = sys.A.partialPivLu().solve(sys.b);
    const LinearOperator A = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = sys.A * v; };
    const LinearOperator none = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = v; };
    GmresSettings settings;
    settings.tolerance = 1e-12;
    settings.restart = 60;
    settings.maxProducts = 200;
    Eigen::VectorXd u;
    const GmresResult full = solveGmres(A, none, sys.b, u, settings);
    EXPECT_TRUE(full.converged);
    EXPECT_LT((u - exact).norm() / exact.norm(), 1e-10);
    EXPECT_LE(full.products, 62);  // at most n Krylov vectors, plus the residual checks
    // Restarted every 8 vectors: still the solution, in more products.
    settings.restart = 8;
    settings.maxProducts = 2000;
    u.resize(0);
    const GmresResult restarted = solveGmres(A, none, sys.b, u, settings);
    EXPECT_TRUE(restarted.converged);
    EXPECT_LT((u - exact).norm() / exact.norm(), 1e-10);
    EXPECT_GT(restarted.products, full.products);
}

TEST(Gmres, APreconditionerCloseToTheInverseConvergesInFewProducts) {
    const NonsymmetricSystem sys(60, 0.05);
    const Eigen::VectorXd exact = sys.A.partialPivLu().solve(sys.b);
    const Eigen::LLT<Eigen::MatrixXd> symmetric(sys.S);
    const LinearOperator A = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = sys.A * v; };
    const LinearOperator byS = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = symmetric.solve(v); };
    const LinearOperator none = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = v; };
    GmresSettings settings;
    settings.tolerance = 1e-10;
    settings.maxProducts = 500;
    Eigen::VectorXd preconditioned = symmetric.solve(sys.b), plain;  // started from S^-1 b, as Newton does
    const GmresResult p = solveGmres(A, byS, sys.b, preconditioned, settings);
    const GmresResult q = solveGmres(A, none, sys.b, plain, settings);
    ASSERT_TRUE(p.converged && q.converged);
    EXPECT_LT((preconditioned - exact).norm() / exact.norm(), 1e-8);
    EXPECT_LT(p.products, q.products / 2);
    // Started at the solution: one product, to check it.
    Eigen::VectorXd atSolution = exact;
    EXPECT_EQ(solveGmres(A, byS, sys.b, atSolution, settings).products, 1);
}

TEST(Gmres, AZeroStartTakesNoProductForItsResidual) {
    // A = 2 I: from u_0 = 0 one Krylov vector solves it, then one product checks the residual.
    int products = 0;
    const LinearOperator A = [&](const Eigen::VectorXd& v, Eigen::VectorXd& out) {
        ++products;
        out = 2 * v;
    };
    const LinearOperator none = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = v; };
    Eigen::VectorXd u = Eigen::VectorXd::Zero(4);
    const GmresResult result = solveGmres(A, none, Eigen::Vector4d(1, 2, 3, 4), u, GmresSettings());
    EXPECT_TRUE(result.converged);
    EXPECT_EQ(result.products, 2);
    EXPECT_EQ(products, 2);
    EXPECT_LT((u - Eigen::Vector4d(0.5, 1, 1.5, 2)).norm(), 1e-14);
}

TEST(Gmres, RejectsBadSettings) {
    const LinearOperator id = [](const Eigen::VectorXd& v, Eigen::VectorXd& out) { out = v; };
    Eigen::VectorXd u;
    GmresSettings settings;
    settings.restart = 0;
    EXPECT_THROW(solveGmres(id, id, Eigen::VectorXd::Ones(3), u, settings), std::invalid_argument);
}

// df = (df/dx) v against the central difference (f(x + h v) - f(x - h v)) / 2h, h = 1e-6.
Eigen::VectorXd centralDifference(const ForceField& ff, const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
    const double h = 1e-6;
    Eigen::VectorXd plus = Eigen::VectorXd::Zero(x.size()), minus = Eigen::VectorXd::Zero(x.size());
    ff.addForce(x + h * v, plus);
    ff.addForce(x - h * v, minus);
    return (plus - minus) / (2 * h);
}

Eigen::VectorXd derivative(const ForceField& ff, const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
    Eigen::VectorXd df = Eigen::VectorXd::Zero(x.size());
    ff.addForceDerivative(x, v, df);
    return df;
}

Eigen::VectorXd newtonStiffnessProduct(const ForceField& ff, const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
    DenseSink K(x.size());
    ff.addNewtonStiffness(x, K);
    return -K.K * v;
}

// SOFA's "large" force: the derivative includes the rotation term that neither R K0 R^T nor the
// corotated energy's Hessian (the Newton tangent) has.
TEST(ForceDerivative, SofaLargeIsTheDerivativeOfItsForce) {
    GradedBox fx;
    const Co sofa(fx.elements, fx.lame, Co::Method::Large, Co::Formulation::Sofa);
    std::mt19937 rng(41);
    std::normal_distribution<double> normal;
    for (int trial = 0; trial < 8; ++trial) {
        SCOPED_TRACE(trial);
        const Eigen::VectorXd x = randomDeformedState(fx.X, 0.2, rng);
        Eigen::VectorXd v(x.size());
        for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = normal(rng);
        const Eigen::VectorXd fd = centralDifference(sofa, x, v), df = derivative(sofa, x, v);
        EXPECT_LT(relMax(df, fd), 1e-7);
        EXPECT_GT(relMax(newtonStiffnessProduct(sofa, x, v), fd), 1e-3);  // the tangent is not the Jacobian
    }
}

// Every other model: the default, -K v with the Newton tangent, is the derivative too (Polar's
// SOFA force is the corotated energy's gradient).
TEST(ForceDerivative, DefaultIsTheDerivativeForEveryOtherModel) {
    GradedBox fx;
    std::vector<NamedModel> models = makeAllModels(fx.elements, fx.lame);
    models.push_back({"CorotationalPolarSofa", std::make_shared<Co>(fx.elements, fx.lame, Co::Method::Polar, Co::Formulation::Sofa)});
    std::mt19937 rng(43);
    std::normal_distribution<double> normal;
    for (const NamedModel& model : models) {
        SCOPED_TRACE(model.name);
        const Eigen::VectorXd x = randomDeformedState(fx.X, 0.1, rng);
        Eigen::VectorXd v(x.size());
        for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = normal(rng);
        EXPECT_LT(relMax(derivative(*model.ff, x, v), centralDifference(*model.ff, x, v)), 1e-6);
    }
}

TEST(ProjectOntoPositive, KeepsPositiveBlocksAndClampsNegativeEigenvalues) {
    std::mt19937 rng(3);
    std::normal_distribution<double> normal;
    Mat12 B;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) B(i, j) = normal(rng);
    Mat12 positive = B * B.transpose(), kept = positive;
    projectOntoPositive(kept);
    EXPECT_LT((kept - positive).norm(), 1e-14 * positive.norm());
    // An indefinite block: its positive part, V max(Lambda, 0) V^T.
    const Mat12 indefinite = B + B.transpose();
    Mat12 projected = indefinite;
    projectOntoPositive(projected);
    const Eigen::SelfAdjointEigenSolver<Mat12> eigen(indefinite);
    const Mat12 expected = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
    EXPECT_LT((projected - expected).norm(), 1e-12 * expected.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat12>(projected).eigenvalues().minCoeff(), -1e-12 * expected.norm());
}

}  // namespace
}  // namespace soro::fem::test
