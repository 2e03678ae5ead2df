// The positive tangent of the hyperelastic models (HyperelasticTetrahedronFEM.h): the element-wise
// projection K_e+ = V max(Lambda, 0) V^T of each element Hessian. It is PSD, equals K_e where K_e
// is PSD, keeps the positive eigenpairs of K_e, and gives a descent direction of the potential
// where the exact tangent is indefinite.
#include "DerivativeCheck.h"
#include "fem/BoxMesh.h"
#include "fem/HyperelasticTetrahedronFEM.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace soro::fem::test {
namespace {

using Hy = HyperelasticTetrahedronFEM;

Eigen::MatrixXd positiveStiffness(const ForceField& ff, const Eigen::VectorXd& x) {
    DenseSink sink(x.size());
    ff.addPositiveStiffness(x, sink);
    return sink.K;
}

Eigen::VectorXd homogeneous(const Eigen::VectorXd& X, const Mat3& A) {
    Eigen::VectorXd x(X.size());
    for (Eigen::Index i = 0; i < X.size() / 3; ++i) x.segment<3>(3 * i) = A * X.segment<3>(3 * i);
    return x;
}

// One element: K is K_e. Under mild stretch K_e is PSD and unchanged; under strong compression
// (StVK at F11 = 0.4, NeoHookean at F11 = 0.3 with shear) it is indefinite and K_e+ is PSD, keeps
// the positive eigenpairs and K_e+ - K_e is PSD (only negative eigenvalues are raised, to 0).
TEST(PositiveStiffness, ElementProjectionIsPositiveAndExactWherePositive) {
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const TetElements el(p, {Tet{0, 1, 2, 3}});
    const Eigen::VectorXd X = el.getRestVector();
    std::mt19937 rng(3);
    for (auto material : {Hy::Material::StVenantKirchhoff, Hy::Material::NeoHookean}) {
        SCOPED_TRACE(material == Hy::Material::NeoHookean ? "NeoHookean" : "StVenantKirchhoff");
        const Hy ff(el, lameFromYoungPoisson(1000.0, 0.3, 1), material);
        // Mild: PSD, unchanged
        Mat3 mild;
        mild << 1.05, 0.02, 0, 0, 0.98, 0.01, 0.03, 0, 1.02;
        const Eigen::VectorXd xm = homogeneous(X, randomRotation(rng) * mild);
        const Eigen::MatrixXd Km = calcStiffness(ff, xm);
        ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Km).eigenvalues().minCoeff(), -1e-12 * Km.norm());
        EXPECT_EQ((positiveStiffness(ff, xm) - Km).cwiseAbs().maxCoeff(), 0.0);
        // Compressed: indefinite
        Mat3 strong;
        strong << (material == Hy::Material::NeoHookean ? 0.3 : 0.4), 0.3, 0, 0, 1, 0, 0, 0, 1;
        const Eigen::VectorXd xs = homogeneous(X, randomRotation(rng) * strong);
        const Eigen::MatrixXd K = calcStiffness(ff, xs), Kp = positiveStiffness(ff, xs);
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
        ASSERT_LT(eig.eigenvalues().minCoeff(), -1e-3 * eig.eigenvalues().maxCoeff()) << "the state should be indefinite";
        const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
        EXPECT_LT((Kp - Kp.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale);
        EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Kp).eigenvalues().minCoeff(), -1e-12 * scale);
        EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Kp - K).eigenvalues().minCoeff(), -1e-12 * scale);
        for (int k = 0; k < 12; ++k) {
            const double l = eig.eigenvalues()(k);
            const Eigen::VectorXd v = eig.eigenvectors().col(k);
            // positive pairs kept, negative ones sent to 0
            EXPECT_LT((Kp * v - std::max(l, 0.0) * v).norm(), 1e-11 * scale) << "eigenvalue " << l;
        }
    }
}

// A 4x1x1-cell bar fixed at x = 0 and compressed to 40% along x (plus noise): the exact StVK
// tangent is indefinite on the free DOFs, the projected one is definite and its Newton direction
// K+ dx = r (r = f_int, no load) decreases the potential W: grad W . dx = -r^T K+^-1 r < 0, and a
// short step along dx lowers W.
TEST(PositiveStiffness, ProjectedTangentGivesDescentDirection) {
    const TetMesh mesh = makeBoxMesh(Vec3(4, 1, 1), 4, 1, 1);
    const TetElements el(mesh.points, mesh.tetrahedra);
    const Eigen::VectorXd X = el.getRestVector();
    std::vector<Eigen::Index> freeDofs;
    for (int i = 0; i < el.getNumNodes(); ++i)
        if (mesh.points[i].x() > 1e-9)
            for (int k = 0; k < 3; ++k) freeDofs.push_back(3 * i + k);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd x = homogeneous(X, Vec3(0.4, 1, 1).asDiagonal());
    for (Eigen::Index i = 0; i < x.size(); ++i)
        if (X(i - i % 3) > 1e-9) x(i) += 0.03 * u(rng);
    const auto restrict = [&](const Eigen::MatrixXd& A) {
        Eigen::MatrixXd B(freeDofs.size(), freeDofs.size());
        for (std::size_t r = 0; r < freeDofs.size(); ++r)
            for (std::size_t c = 0; c < freeDofs.size(); ++c) B(r, c) = A(freeDofs[r], freeDofs[c]);
        return B;
    };
    const Hy ff(el, lameFromYoungPoisson(1000.0, 0.3, el.getNumElements()), Hy::Material::StVenantKirchhoff);
    const Eigen::MatrixXd K = restrict(calcStiffness(ff, x)), Kp = restrict(positiveStiffness(ff, x));
    ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues().minCoeff(), 0) << "the state should be indefinite";
    const Eigen::LLT<Eigen::MatrixXd> llt(Kp);
    ASSERT_EQ(llt.info(), Eigen::Success) << "the projected tangent should be definite on the free DOFs";
    const Eigen::VectorXd fAll = calcForce(ff, x);
    Eigen::VectorXd r(freeDofs.size());
    for (std::size_t k = 0; k < freeDofs.size(); ++k) r(k) = fAll(freeDofs[k]);
    const Eigen::VectorXd dxFree = llt.solve(r);
    const double slope = -r.dot(dxFree);  // grad W . dx with grad W = -f
    EXPECT_LT(slope, -1e-6 * r.norm() * dxFree.norm());
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(x.size());
    for (std::size_t k = 0; k < freeDofs.size(); ++k) dx(freeDofs[k]) = dxFree(k);
    const double t = 1e-3 / dx.cwiseAbs().maxCoeff();  // a 1 um step
    EXPECT_LT(ff.calcEnergy(x + t * dx), ff.calcEnergy(x));
}

}  // namespace
}  // namespace soro::fem::test
