// The Sofa formulation of the corotational force field (CorotationalTetrahedronFEM.h), against
// an independent per-element computation:
//   f_e = -R K0_e (R^T x_e - x0_e),   K_e = R K0_e R^T
// with K0_e from LinearTetrahedronFEM and R recomputed here (Large: Gram-Schmidt of the first two
// edges, R = Q Q0^T; Polar: R = U V^T from Eigen's JacobiSVD of F). Also: the stiffness is the
// derivative of the force at frozen R and the full derivative adds the rotation term, rigid
// motions give no force, Sofa and Energy agree for Polar (force) and to O(strain^2) for Large,
// and the Trunk's sliver tetrahedra give finite forces under large deformations.
#include "DerivativeCheck.h"
#include "Models.h"
#include "fem/BoxMesh.h"
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"
#include "mesh/MeshReader.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <numeric>

namespace soro::fem::test {
namespace {

using Co = CorotationalTetrahedronFEM;

using Fixture = GradedBox;  // Models.h

// The 12x12 K0_e of every element, in element order, from LinearTetrahedronFEM.
std::vector<Mat12> linearElementStiffness(const TetElements& el, const std::vector<Lame>& lame) {
    struct Collect : ElementMatrixSink {
        std::vector<Mat12> blocks;
        void addElementMatrix(const Tet&, const Mat12& Ke) override { blocks.push_back(Ke); }
    } collect;
    LinearTetrahedronFEM(el, lame).addStiffness(el.getRestVector(), collect);
    return collect.blocks;
}

Eigen::Matrix<double, 12, 1> gather(const Eigen::VectorXd& x, const Tet& t) {
    Eigen::Matrix<double, 12, 1> v;
    for (int a = 0; a < 4; ++a) v.segment<3>(3 * a) = x.segment<3>(3 * t[a]);
    return v;
}

// Orthonormal frame of the first two edges by Gram-Schmidt.
Mat3 gramSchmidtFrame(const Eigen::Matrix<double, 12, 1>& p) {
    const Vec3 e1 = p.segment<3>(3) - p.segment<3>(0), e2 = p.segment<3>(6) - p.segment<3>(0);
    const Vec3 a = e1.normalized();
    const Vec3 b = (e2 - a.dot(e2) * a).normalized();
    Mat3 Q;
    Q << a, b, a.cross(b);
    return Q;
}

// F = Ds Dm^-1 from the nodes.
Mat3 deformationGradient(const Eigen::Matrix<double, 12, 1>& p, const Eigen::Matrix<double, 12, 1>& P) {
    Mat3 Ds, Dm;
    for (int a = 0; a < 3; ++a) {
        Ds.col(a) = p.segment<3>(3 * a + 3) - p.segment<3>(0);
        Dm.col(a) = P.segment<3>(3 * a + 3) - P.segment<3>(0);
    }
    return Ds * Dm.inverse();
}

// The rotation of element nodes p (rest P), independently of the field.
Mat3 referenceRotation(Co::Method method, const Eigen::Matrix<double, 12, 1>& p, const Eigen::Matrix<double, 12, 1>& P) {
    if (method == Co::Method::Large) return gramSchmidtFrame(p) * gramSchmidtFrame(P).transpose();
    Eigen::JacobiSVD<Mat3> svd(deformationGradient(p, P), Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 U = svd.matrixU();
    if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) = -U.col(2);
    return U * svd.matrixV().transpose();
}

Eigen::Matrix<double, 12, 12> blockRotation(const Mat3& R) {
    Eigen::Matrix<double, 12, 12> B = Eigen::Matrix<double, 12, 12>::Zero();
    for (int a = 0; a < 4; ++a) B.block<3, 3>(3 * a, 3 * a) = R;
    return B;
}

// The reference model: rotations per element (fixed once computed) and f, K from them.
struct Reference {
    const TetElements& el;
    std::vector<Mat12> K0;
    Eigen::VectorXd X;
    Reference(const TetElements& elements, const std::vector<Lame>& lame)
        : el(elements), K0(linearElementStiffness(elements, lame)), X(elements.getRestVector()) {}

    std::vector<Mat3> rotations(Co::Method method, const Eigen::VectorXd& x) const {
        std::vector<Mat3> R;
        for (int e = 0; e < el.getNumElements(); ++e) R.push_back(referenceRotation(method, gather(x, el.getTet(e)), gather(X, el.getTet(e))));
        return R;
    }
    // f = -sum_e R K0_e (R^T x_e - x0_e) with the given rotations
    Eigen::VectorXd force(const std::vector<Mat3>& R, const Eigen::VectorXd& x) const {
        Eigen::VectorXd f = Eigen::VectorXd::Zero(x.size());
        for (int e = 0; e < el.getNumElements(); ++e) {
            const Tet& t = el.getTet(e);
            const Mat12 B = blockRotation(R[e]);
            const Eigen::Matrix<double, 12, 1> fe = -B * K0[e] * (B.transpose() * gather(x, t) - gather(X, t));
            for (int a = 0; a < 4; ++a) f.segment<3>(3 * t[a]) += fe.segment<3>(3 * a);
        }
        return f;
    }
    // K = sum_e R K0_e R^T
    Eigen::MatrixXd stiffness(const std::vector<Mat3>& R) const {
        DenseSink sink(X.size());
        for (int e = 0; e < el.getNumElements(); ++e) {
            const Mat12 B = blockRotation(R[e]);
            sink.addElementMatrix(el.getTet(e), B * K0[e] * B.transpose());
        }
        return sink.K;
    }
};

const char* name(Co::Method m) { return m == Co::Method::Large ? "Large" : "Polar"; }

// (a) The force is -R K0 (R^T x - x0), element by element, on random states with large
// rotations (strains ~ 0.2), through addForce and addForceAndStiffness.
TEST(CorotationalSofa, ForceEqualsIndependentRotatedLinearForce) {
    Fixture fx;
    const Reference ref(fx.elements, fx.lame);
    std::mt19937 rng(17);
    for (auto method : {Co::Method::Large, Co::Method::Polar}) {
        SCOPED_TRACE(name(method));
        const Co sofa(fx.elements, fx.lame, method, Co::Formulation::Sofa);
        for (int trial = 0; trial < 10; ++trial) {
            const Eigen::VectorXd x = randomDeformedState(fx.X, 0.15, rng);
            const Eigen::VectorXd fRef = ref.force(ref.rotations(method, x), x);
            EXPECT_LT(relMax(calcForce(sofa, x), fRef), 1e-10) << "trial " << trial;
            Eigen::VectorXd f = Eigen::VectorXd::Zero(x.size());
            DenseSink K(x.size());
            sofa.addForceAndStiffness(x, f, K);
            EXPECT_LT(relMax(f, fRef), 1e-10) << "trial " << trial;
        }
    }
}

// (b) The stiffness is R K0 R^T assembled independently, symmetric and positive semi-definite
// (six rigid modes); addForceAndStiffness and addPositiveStiffness give the same.
TEST(CorotationalSofa, StiffnessEqualsRotatedLinearStiffnessAndIsPositive) {
    Fixture fx;
    const Reference ref(fx.elements, fx.lame);
    std::mt19937 rng(23);
    for (auto method : {Co::Method::Large, Co::Method::Polar}) {
        SCOPED_TRACE(name(method));
        const Co sofa(fx.elements, fx.lame, method, Co::Formulation::Sofa);
        for (int trial = 0; trial < 5; ++trial) {
            const Eigen::VectorXd x = randomDeformedState(fx.X, 0.15, rng);
            const Eigen::MatrixXd KRef = ref.stiffness(ref.rotations(method, x));
            const Eigen::MatrixXd K = calcStiffness(sofa, x);
            EXPECT_LT(relMax(K, KRef), 1e-10) << "trial " << trial;
            EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-14 * K.cwiseAbs().maxCoeff());
            const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
            EXPECT_GT(eig.minCoeff(), -1e-12 * eig.maxCoeff()) << "trial " << trial;
            EXPECT_GT(eig(6), 1e-6 * eig.maxCoeff()) << "only the six rigid modes are free";
            Eigen::VectorXd f = Eigen::VectorXd::Zero(x.size());
            DenseSink both(x.size()), positive(x.size());
            sofa.addForceAndStiffness(x, f, both);
            sofa.addPositiveStiffness(x, positive);
            EXPECT_LT(relMax(both.K, KRef), 1e-10);
            EXPECT_LT(relMax(positive.K, KRef), 1e-10);
        }
    }
}

// (c) The stiffness is the derivative of the force at frozen R, d/dx of -R K0 (R^T x - x0) with
// R held; the full derivative of the force adds the rotation term
//   d/dx_j f = -K dx_j - sum_e (dR K0 u_e + R K0 dR^T x_e),  dR = dR_e/dx_j,
// which is what the Sofa formulation leaves out (and what makes it no energy gradient for Large).
TEST(CorotationalSofa, StiffnessIsForceDerivativeAtFrozenRotation) {
    Fixture fx;
    const Reference ref(fx.elements, fx.lame);
    std::mt19937 rng(29);
    const double h = 1e-5;
    for (auto method : {Co::Method::Large, Co::Method::Polar}) {
        SCOPED_TRACE(name(method));
        const Co sofa(fx.elements, fx.lame, method, Co::Formulation::Sofa);
        const Eigen::VectorXd x = randomDeformedState(fx.X, 0.15, rng);
        const std::vector<Mat3> R = ref.rotations(method, x);
        const Eigen::MatrixXd K = calcStiffness(sofa, x);
        Eigen::MatrixXd frozenFD(x.size(), x.size()), fullFD(x.size(), x.size()), rotationTerm(x.size(), x.size());
        Eigen::VectorXd xp = x, xm = x;
        for (Eigen::Index j = 0; j < x.size(); ++j) {
            xp(j) = x(j) + h;
            xm(j) = x(j) - h;
            frozenFD.col(j) = -(ref.force(R, xp) - ref.force(R, xm)) / (2 * h);
            fullFD.col(j) = -(calcForce(sofa, xp) - calcForce(sofa, xm)) / (2 * h);
            // rotation term by central differences of the rotations alone: -(d/dx_j f)|_x fixed
            const std::vector<Mat3> Rp = ref.rotations(method, xp), Rm = ref.rotations(method, xm);
            std::vector<Mat3> dR;
            for (std::size_t e = 0; e < R.size(); ++e) dR.push_back((Rp[e] - Rm[e]) / (2 * h));
            Eigen::VectorXd col = Eigen::VectorXd::Zero(x.size());
            for (int e = 0; e < fx.elements.getNumElements(); ++e) {
                const Tet& t = fx.elements.getTet(e);
                const Mat12 B = blockRotation(R[e]), dB = blockRotation(dR[e]);
                const Eigen::Matrix<double, 12, 1> xe = gather(x, t), x0e = gather(fx.X, t);
                const Eigen::Matrix<double, 12, 1> c = dB * ref.K0[e] * (B.transpose() * xe - x0e) + B * ref.K0[e] * dB.transpose() * xe;
                for (int a = 0; a < 4; ++a) col.segment<3>(3 * t[a]) += c.segment<3>(3 * a);
            }
            rotationTerm.col(j) = col;
            xp(j) = x(j);
            xm(j) = x(j);
        }
        const double frozenErr = relMax(frozenFD, K);
        const double fullVsK = relMax(fullFD, K);
        const double fullVsKPlusRotation = relMax(fullFD, K + rotationTerm);
        std::printf("%s: |K - frozen-R FD| %.2g, |K - full FD| %.2g, |K + rotation term - full FD| %.2g (relative)\n",
                    name(method), frozenErr, fullVsK, fullVsKPlusRotation);
        EXPECT_LT(frozenErr, 1e-8);
        EXPECT_GT(fullVsK, 1e-3);  // the rotation term is O(stress) at strains ~ 0.2
        EXPECT_LT(fullVsKPlusRotation, 1e-6);
        if (method == Co::Method::Polar) {
            // Polar: the Sofa force is the energy gradient, so its full derivative is the Energy Hessian
            const Co energy(fx.elements, fx.lame, method, Co::Formulation::Energy);
            EXPECT_LT(relMax(fullFD, calcStiffness(energy, x)), 1e-6);
        }
    }
}

// (d) A rigid rotation and translation of the rest shape gives no force, energy or stress.
TEST(CorotationalSofa, RigidMotionGivesNoForce) {
    Fixture fx;
    std::mt19937 rng(31);
    for (auto method : {Co::Method::Large, Co::Method::Polar}) {
        SCOPED_TRACE(name(method));
        const Co sofa(fx.elements, fx.lame, method, Co::Formulation::Sofa);
        for (int trial = 0; trial < 4; ++trial) {
            const Mat3 Q = randomRotation(rng);
            const Vec3 t = Vec3(5, -3, 2) * (trial + 1);
            Eigen::VectorXd x(fx.X.size());
            for (Eigen::Index i = 0; i < x.size() / 3; ++i) x.segment<3>(3 * i) = Q * fx.X.segment<3>(3 * i) + t;
            const double forceScale = 1000 * 1.0;  // E times a 1 mm^2 face (mN)
            EXPECT_LT(calcForce(sofa, x).cwiseAbs().maxCoeff(), 1e-10 * forceScale);
            EXPECT_LT(std::abs(sofa.calcEnergy(x)), 1e-10 * forceScale);
            const std::vector<double> vm = sofa.calcVonMisesStress(x);
            EXPECT_LT(*std::max_element(vm.begin(), vm.end()), 1e-10 * 1000);
        }
    }
}

// (e) Polar: the Sofa force is the Energy force (the polar rotation makes R K0 (R^T x - x0) the
// exact energy gradient); the energies are the same; only the tangents differ. hasPotential.
TEST(CorotationalSofa, PolarForceEqualsEnergyForce) {
    Fixture fx;
    const Co sofa(fx.elements, fx.lame, Co::Method::Polar, Co::Formulation::Sofa);
    const Co energy(fx.elements, fx.lame, Co::Method::Polar, Co::Formulation::Energy);
    std::mt19937 rng(37);
    for (int trial = 0; trial < 10; ++trial) {
        const Eigen::VectorXd x = randomDeformedState(fx.X, 0.15, rng);
        EXPECT_LT(relMax(calcForce(sofa, x), calcForce(energy, x)), 1e-13) << "trial " << trial;
        EXPECT_NEAR(sofa.calcEnergy(x), energy.calcEnergy(x), 1e-13 * energy.calcEnergy(x));
        // and it is the gradient of the energy (the harness's force check)
        if (trial == 0) EXPECT_LT(checkDerivatives(sofa, x, 1e-5).force, 1e-6);
    }
    EXPECT_TRUE(sofa.hasPotential());
    EXPECT_TRUE(energy.hasPotential());
    EXPECT_FALSE(Co(fx.elements, fx.lame, Co::Method::Large, Co::Formulation::Sofa).hasPotential());
    EXPECT_TRUE(Co(fx.elements, fx.lame, Co::Method::Large, Co::Formulation::Energy).hasPotential());
    // The constructors without a formulation keep the Energy model
    EXPECT_EQ(Co(fx.elements, fx.lame, Co::Method::Large).getFormulation(), Co::Formulation::Energy);
}

// (f) Large, small strain: Sofa and Energy differ by the rotation-derivative force Q Z U2^-T D2^T,
// Z = O(|H| |sigma|) = O(strain^2): dividing the strain by 10 divides the difference by ~100.
TEST(CorotationalSofa, LargeAgreesWithEnergyToSecondOrderInStrain) {
    Fixture fx;
    const Co sofa(fx.elements, fx.lame, Co::Method::Large, Co::Formulation::Sofa);
    const Co energy(fx.elements, fx.lame, Co::Method::Large, Co::Formulation::Energy);
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd direction(fx.X.size());
    for (Eigen::Index i = 0; i < direction.size(); ++i) direction(i) = u(rng);
    const Mat3 Q = randomRotation(rng);
    std::vector<double> difference, force;
    for (double strain : {1e-2, 1e-3, 1e-4}) {
        Eigen::VectorXd x(fx.X.size());
        for (Eigen::Index i = 0; i < x.size() / 3; ++i)
            x.segment<3>(3 * i) = Q * (fx.X.segment<3>(3 * i) + strain * direction.segment<3>(3 * i)) + Vec3(1, 2, 3);
        const Eigen::VectorXd fs = calcForce(sofa, x), fe = calcForce(energy, x);
        difference.push_back((fs - fe).norm());
        force.push_back(fe.norm());
        std::printf("strain %.0e: |f_sofa - f_energy| / |f| = %.3g\n", strain, difference.back() / force.back());
    }
    for (std::size_t k = 0; k + 1 < difference.size(); ++k) {
        const double order = std::log10(difference[k] / difference[k + 1]);
        EXPECT_GT(order, 1.9) << "step " << k;
        EXPECT_LT(order, 2.1) << "step " << k;
        EXPECT_NEAR(std::log10(force[k] / force[k + 1]), 1.0, 0.05);
    }
    EXPECT_LT(difference.back() / force.back(), 1e-3);
}

// (g) The SoftRobots Trunk mesh has sliver tetrahedra (0.16 mm^3 beside a median of 17 mm^3).
// Its smallest elements under large deformations (random, collapsed to a point, a line or a
// plane, inverted, shrunk by 1e-8) give finite forces, stiffness, energy and stress.
TEST(CorotationalSofa, TrunkSliversGiveFiniteForces) {
    const std::string path = std::string(SORO_SHARED_DIR) + "/data/softrobots-trunk/trunk.vtk";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
    mesh::VolumeMesh trunk = mesh::readMesh(path);
    mesh::validateMesh(trunk, path, true);
    const TetElements all(trunk.points, trunk.tetrahedra);
    // The 40 smallest elements, as a mesh of their own (nodes renumbered)
    std::vector<int> order(all.getNumElements());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return all.getRest(a).volume < all.getRest(b).volume; });
    const double median = all.getRest(order[order.size() / 2]).volume;
    std::printf("trunk: %d tetrahedra, smallest %.3g mm^3, median %.3g mm^3\n", all.getNumElements(),
                all.getRest(order[0]).volume, median);
    ASSERT_LT(all.getRest(order[0]).volume, 0.05 * median);
    std::vector<Vec3> points;
    std::vector<Tet> tets;
    for (int k = 0; k < 40; ++k) {
        Tet t = all.getTet(order[k]);
        for (int& n : t) {
            points.push_back(trunk.points[n]);
            n = static_cast<int>(points.size()) - 1;
        }
        tets.push_back(t);
    }
    const TetElements slivers(points, tets);
    const Eigen::VectorXd X = slivers.getRestVector();
    std::vector<Eigen::VectorXd> states;
    std::mt19937 rng(43);
    for (double amplitude : {0.3, 1.0, 3.0}) states.push_back(randomDeformedState(X, amplitude, rng));
    const int cases = 5;
    for (int c = 0; c < cases; ++c) {
        Eigen::VectorXd x = X;
        for (const Tet& t : tets) {
            const Vec3 p0 = X.segment<3>(3 * t[0]), p1 = X.segment<3>(3 * t[1]), p2 = X.segment<3>(3 * t[2]);
            for (int a = 0; a < 4; ++a) {
                Eigen::Ref<Eigen::VectorXd> xa = x.segment(3 * t[a], 3);
                const Vec3 pa = X.segment<3>(3 * t[a]);
                switch (c) {
                    case 0: xa = p0; break;                                   // all on one point
                    case 1: xa = p0 + (a % 2) * (p1 - p0) * (1 + a); break;   // on a line
                    case 2: if (a == 3) xa = (p0 + p1 + p2) / 3; break;       // flat: node 3 in the first face
                    case 3: if (a == 1) xa = 2 * p0 - pa; break;              // inverted: node 1 mirrored
                    case 4: xa = p0 + 1e-8 * (pa - p0); break;                // shrunk by 1e-8
                }
            }
        }
        states.push_back(x);
    }
    for (auto method : {Co::Method::Large, Co::Method::Polar})
        for (auto formulation : {Co::Formulation::Sofa, Co::Formulation::Energy}) {
            const Co field(slivers, lameFromYoungPoisson(450.0, 0.45, tets.size()), method, formulation);
            for (std::size_t s = 0; s < states.size(); ++s) {
                SCOPED_TRACE(std::string(name(method)) + (formulation == Co::Formulation::Sofa ? " sofa" : " energy") +
                             ", state " + std::to_string(s));
                const Eigen::VectorXd f = calcForce(field, states[s]);
                EXPECT_TRUE(f.allFinite());
                EXPECT_TRUE(std::isfinite(field.calcEnergy(states[s])));
                const std::vector<double> vm = field.calcVonMisesStress(states[s]);
                EXPECT_TRUE(std::all_of(vm.begin(), vm.end(), [](double v) { return std::isfinite(v); }));
                if (formulation == Co::Formulation::Sofa) {
                    // Sofa's tangent R K0 R^T is finite too (Energy's may be singular on a collapsed element)
                    EXPECT_TRUE(calcStiffness(field, states[s]).allFinite());
                    Eigen::VectorXd fb = Eigen::VectorXd::Zero(X.size());
                    DenseSink K(X.size());
                    field.addForceAndStiffness(states[s], fb, K);
                    EXPECT_TRUE(fb.allFinite() && K.K.allFinite());
                }
            }
        }
}

}  // namespace
}  // namespace soro::fem::test
