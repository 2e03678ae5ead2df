// Patch test: an affine field x = A X + b imposed on the boundary of a box mesh is reproduced in
// the interior (to 1e-10 mm) by the equilibrium solve. Linear elasticity: one linear solve.
// Polar corotational and the hyperelastic models: Newton on the interior DOFs with a finite
// deformation (their P depends on F only, so a homogeneous F is an equilibrium). The Large
// corotational method is excluded on purpose: its rotation depends on each element's edge
// directions, so a finite homogeneous F does not give the same stress in every element.
#include "DerivativeCheck.h"
#include "Models.h"
#include "fem/BoxMesh.h"

#include <gtest/gtest.h>

namespace soro::fem::test {
namespace {

struct Patch {
    TetMesh mesh = makeBoxMesh(Vec3(3, 2.5, 2), 3, 3, 3);  // 8 interior nodes
    TetElements elements{mesh.points, mesh.tetrahedra};
    std::vector<int> interiorDofs;
    Patch() {
        for (int k = 1; k < 3; ++k)
            for (int j = 1; j < 3; ++j)
                for (int i = 1; i < 3; ++i)
                    for (int c = 0; c < 3; ++c) interiorDofs.push_back(3 * (i + 4 * (j + 4 * k)) + c);
    }
    Eigen::VectorXd affine(const Mat3& A, const Vec3& b) const {
        Eigen::VectorXd x(3 * mesh.points.size());
        for (std::size_t i = 0; i < mesh.points.size(); ++i) x.segment<3>(3 * i) = A * mesh.points[i] + b;
        return x;
    }
    // Newton on the interior DOFs: K_ii dx_i = f_i, from x with the interior moved by up to
    // `perturbation` mm away from the affine field.
    Eigen::VectorXd solve(const ForceField& ff, Eigen::VectorXd x, double perturbation, int iterations) const {
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-1, 1);
        for (int d : interiorDofs) x(d) += perturbation * u(rng);
        const Eigen::Index m = interiorDofs.size();
        for (int it = 0; it < iterations; ++it) {
            const Eigen::VectorXd f = calcForce(ff, x);
            const Eigen::MatrixXd K = calcStiffness(ff, x);
            Eigen::MatrixXd Kii(m, m);
            Eigen::VectorXd fi(m);
            for (Eigen::Index r = 0; r < m; ++r) {
                fi(r) = f(interiorDofs[r]);
                for (Eigen::Index c = 0; c < m; ++c) Kii(r, c) = K(interiorDofs[r], interiorDofs[c]);
            }
            const Eigen::VectorXd dx = Kii.ldlt().solve(fi);
            for (Eigen::Index r = 0; r < m; ++r) x(interiorDofs[r]) += dx(r);
        }
        return x;
    }
};

double interiorError(const Patch& p, const Eigen::VectorXd& x, const Eigen::VectorXd& exact) {
    double err = 0;
    for (int d : p.interiorDofs) err = std::max(err, std::abs(x(d) - exact(d)));
    return err;
}

TEST(PatchTest, LinearReproducesAffineField) {
    Patch p;
    const LinearTetrahedronFEM lin(p.elements, lameFromYoungPoisson(1000.0, 0.3, p.mesh.tetrahedra.size()));
    Mat3 A;
    A << 1.02, 0.01, -0.03, 0.015, 0.97, 0.02, -0.01, 0.025, 1.04;
    const Eigen::VectorXd exact = p.affine(A, Vec3(0.3, -0.2, 0.1));
    EXPECT_LT(interiorError(p, p.solve(lin, exact, 0.2, 1), exact), 1e-10);
}

TEST(PatchTest, NonlinearModelsReproduceFiniteAffineField) {
    Patch p;
    const std::vector<Lame> lame = lameFromYoungPoisson(1000.0, 0.3, p.mesh.tetrahedra.size());
    std::mt19937 rng(21);
    Mat3 A;
    A << 1.15, 0.1, -0.05, 0.05, 0.9, 0.1, -0.08, 0.05, 1.1;
    const Eigen::VectorXd exact = p.affine(randomRotation(rng) * A, Vec3(1, 2, -1));
    for (const auto& m : makeAllModels(p.elements, lame)) {
        if (m.name == "Linear" || m.name == "CorotationalLarge") continue;
        SCOPED_TRACE(m.name);
        EXPECT_LT(interiorError(p, p.solve(*m.ff, exact, 0.2, 12), exact), 1e-10);
    }
}

}  // namespace
}  // namespace soro::fem::test
