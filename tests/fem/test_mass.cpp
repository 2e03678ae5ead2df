// Masses: uniform, lumped and consistent mesh mass of linear tetrahedra.
#include "DerivativeCheck.h"
#include "fem/BoxMesh.h"
#include "fem/TetMass.h"

#include <gtest/gtest.h>
#include <numeric>

namespace soro::fem::test {
namespace {

TEST(UniformMass, VertexAndTotal) {
    EXPECT_EQ(calcUniformVertexMass(5, 0.25), std::vector<double>(5, 0.25));
    const std::vector<double> m = calcUniformTotalMass(8, 2.0);
    EXPECT_EQ(m, std::vector<double>(8, 0.25));
    EXPECT_THROW(calcUniformVertexMass(3, 0.0), std::invalid_argument);
    EXPECT_THROW(calcUniformTotalMass(3, -1.0), std::invalid_argument);
    EXPECT_THROW(calcUniformTotalMass(0, 1.0), std::invalid_argument);
}

TEST(MeshMatrixMass, ConsistentAndLumpedTotalIsRhoV) {
    const TetMesh mesh = makeBoxMesh(Vec3(3, 2, 1), 3, 2, 2);
    const TetElements el(mesh.points, mesh.tetrahedra);
    const double rho = 1.1e-6, V = 6.0;  // kg/mm^3, mm^3
    EXPECT_NEAR(el.getTotalVolume(), V, 1e-12);
    for (bool lumping : {false, true}) {
        const MeshMatrixMass mass(el, rho, lumping);
        EXPECT_NEAR(mass.calcTotalMass(), rho * V, 1e-15);
        // Assembled matrix: every 3x3 block is a multiple of I3, so the x-x part sums to rho V
        DenseSink M(3 * el.getNumNodes());
        mass.addMassMatrix(M);
        EXPECT_NEAR(M.K.sum() / 3, rho * V, 1e-15);
        Eigen::MatrixXd xx(el.getNumNodes(), el.getNumNodes());
        for (int i = 0; i < el.getNumNodes(); ++i)
            for (int j = 0; j < el.getNumNodes(); ++j) {
                xx(i, j) = M.K(3 * i, 3 * j);
                EXPECT_EQ(M.K(3 * i, 3 * j + 1), 0.0);
                EXPECT_EQ(M.K(3 * i + 2, 3 * j + 2), xx(i, j));
            }
        EXPECT_NEAR(xx.sum(), rho * V, 1e-15);
        // Lumped masses are the row sums of the consistent matrix
        const std::vector<double> lumped = mass.calcLumpedMass();
        EXPECT_NEAR(std::accumulate(lumped.begin(), lumped.end(), 0.0), rho * V, 1e-15);
        for (int i = 0; i < el.getNumNodes(); ++i) EXPECT_NEAR(xx.row(i).sum(), lumped[i], 1e-18);
        if (lumping) EXPECT_NEAR((xx - Eigen::MatrixXd(xx.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0, 0);
    }
}

TEST(MeshMatrixMass, ConsistentElementMatrixPattern) {
    // One unit tetrahedron: M_ab = rho V / 20 (1 + d_ab) I3, positive definite
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const MeshMatrixMass mass(TetElements(p, {Tet{0, 1, 2, 3}}), 2.0, false);
    DenseSink M(12);
    mass.addMassMatrix(M);
    const double V = 1.0 / 6;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            EXPECT_NEAR((M.K.block<3, 3>(3 * a, 3 * b) - 2.0 * V / 20 * (a == b ? 2 : 1) * Mat3::Identity()).norm(), 0,
                        1e-15);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M.K).eigenvalues().minCoeff(), 0);
}

TEST(MeshMatrixMass, PerElementDensityAndValidation) {
    const TetMesh mesh = makeBoxMesh(Vec3(1, 1, 1), 1, 1, 1);
    const TetElements el(mesh.points, mesh.tetrahedra);
    std::vector<double> rho(6);
    for (int e = 0; e < 6; ++e) rho[e] = 1.0 + e;
    const MeshMatrixMass mass(el, rho, true);
    double expected = 0;
    for (int e = 0; e < 6; ++e) expected += rho[e] * el.getRest(e).volume;
    EXPECT_NEAR(mass.calcTotalMass(), expected, 1e-14);
    EXPECT_THROW(MeshMatrixMass(el, 0.0, true), std::invalid_argument);
    EXPECT_THROW(MeshMatrixMass(el, std::vector<double>{1, 2}, true), std::invalid_argument);
    rho[3] = -1;
    EXPECT_THROW(MeshMatrixMass(el, rho, false), std::invalid_argument);
}

}  // namespace
}  // namespace soro::fem::test
