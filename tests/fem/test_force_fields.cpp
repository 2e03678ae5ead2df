// Properties of the tetrahedral force fields: rigid invariance, small-load limit, stiffness at
// rest, inverted elements, von Mises stress, input validation.
#include "DerivativeCheck.h"
#include "Models.h"
#include "fem/BoxMesh.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <gtest/gtest.h>

namespace soro::fem::test {
namespace {

constexpr double kE = 1000, kNu = 0.35;  // kPa

struct Fixture {
    TetMesh mesh = makeBoxMesh(Vec3(3, 2, 2), 3, 2, 2);  // 72 tets, 1 mm cells
    TetElements elements{mesh.points, mesh.tetrahedra};
    std::vector<Lame> lame = lameFromYoungPoisson(kE, kNu, mesh.tetrahedra.size());
    Eigen::VectorXd X = elements.getRestVector();
    std::vector<NamedModel> models = makeAllModels(elements, lame);
};

Eigen::VectorXd transform(const Eigen::VectorXd& X, const Mat3& A, const Vec3& t) {
    Eigen::VectorXd x(X.size());
    for (Eigen::Index i = 0; i < X.size() / 3; ++i) x.segment<3>(3 * i) = A * X.segment<3>(3 * i) + t;
    return x;
}

TEST(ForceFields, RigidMotionGivesNoForceNoEnergy) {
    Fixture fx;
    std::mt19937 rng(7);
    const double V = fx.elements.getTotalVolume();
    const double energyScale = kE * V;  // mN.mm
    const double forceScale = kE * 1.0; // mN: E times a 1 mm^2 cell face
    for (int trial = 0; trial < 4; ++trial) {
        const Eigen::VectorXd x = transform(fx.X, randomRotation(rng), Vec3(5, -3, 2) * trial);
        for (const auto& m : fx.models) {
            if (m.name == "Linear") continue;  // not rotation invariant by design
            SCOPED_TRACE(m.name);
            EXPECT_LT(std::abs(m.ff->calcEnergy(x)), 1e-9 * energyScale);
            EXPECT_LT(calcForce(*m.ff, x).cwiseAbs().maxCoeff(), 1e-9 * forceScale);
            const std::vector<double> vm = m.ff->calcVonMisesStress(x);
            EXPECT_LT(*std::max_element(vm.begin(), vm.end()), 1e-9 * kE);
        }
    }
}

TEST(ForceFields, LinearTranslationGivesNoForce) {
    Fixture fx;
    const Eigen::VectorXd x = transform(fx.X, Mat3::Identity(), Vec3(1, 2, 3));
    const auto& lin = *fx.models[0].ff;
    EXPECT_LT(std::abs(lin.calcEnergy(x)), 1e-12 * kE);
    EXPECT_LT(calcForce(lin, x).cwiseAbs().maxCoeff(), 1e-12 * kE);
}

TEST(ForceFields, SmallLoadLimitAgreesWithLinear) {
    Fixture fx;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd x = fx.X;
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 1e-6 * u(rng);  // mm, on 1 mm cells
    const Eigen::VectorXd fLin = calcForce(*fx.models[0].ff, x);
    const double WLin = fx.models[0].ff->calcEnergy(x);
    for (const auto& m : fx.models) {
        SCOPED_TRACE(m.name);
        const Eigen::VectorXd f = calcForce(*m.ff, x);
        EXPECT_LT((f - fLin).cwiseAbs().maxCoeff(), 1e-4 * fLin.cwiseAbs().maxCoeff());
        EXPECT_NEAR(m.ff->calcEnergy(x), WLin, 1e-4 * WLin);
    }
}

TEST(ForceFields, StiffnessAtRestIsLinearK0SymmetricPositiveSemiDefinite) {
    Fixture fx;
    const Eigen::MatrixXd K0 = calcStiffness(*fx.models[0].ff, fx.X);
    const double scale = K0.cwiseAbs().maxCoeff();
    // Symmetric, PSD, exactly 6 rigid-body zero modes for a connected mesh
    EXPECT_LT((K0 - K0.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale);
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K0).eigenvalues();
    EXPECT_GT(ev.minCoeff(), -1e-10 * ev.maxCoeff());
    EXPECT_LT(ev(5), 1e-10 * ev.maxCoeff());
    EXPECT_GT(ev(6), 1e-4 * ev.maxCoeff());
    // Every model has K0 as its tangent at rest
    for (const auto& m : fx.models) {
        SCOPED_TRACE(m.name);
        EXPECT_LT((calcStiffness(*m.ff, fx.X) - K0).cwiseAbs().maxCoeff(), 1e-12 * scale);
    }
}

TEST(ForceFields, LinearStiffnessIsClosedFormK0) {
    // K0_ab = V0 (lambda g_a g_b^T + mu g_b g_a^T + mu (g_a.g_b) I) on one element
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1.2, 0.1, 0), Vec3(0.2, 0.9, 0.1), Vec3(0.1, 0.2, 1.1)};
    const LinearTetrahedronFEM lin(p, {Tet{0, 1, 2, 3}}, kE, kNu);
    const Lame m = lin.getLame()[0];
    const TetRest& r = lin.getElements().getRest(0);
    Eigen::VectorXd x(12);
    for (int a = 0; a < 4; ++a) x.segment<3>(3 * a) = p[a];
    const Eigen::MatrixXd K = calcStiffness(lin, x);
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            const Vec3 ga = r.G.col(a), gb = r.G.col(b);
            const Mat3 Kab = r.volume * (m.lambda * ga * gb.transpose() + m.mu * gb * ga.transpose() +
                                         m.mu * ga.dot(gb) * Mat3::Identity());
            EXPECT_LT((K.block<3, 3>(3 * a, 3 * b) - Kab).cwiseAbs().maxCoeff(), 1e-12 * kE);
        }
}

TEST(ForceFields, NeoHookeanInvertedElementIsDetected) {
    Fixture fx;
    using Hy = HyperelasticTetrahedronFEM;
    const Hy neo(fx.elements, fx.lame, Hy::Material::NeoHookean);
    // Push node 0 of element 0 through its opposite face
    Eigen::VectorXd x = fx.X;
    const Tet& t = fx.elements.getTet(0);
    const Vec3 c = (fx.mesh.points[t[1]] + fx.mesh.points[t[2]] + fx.mesh.points[t[3]]) / 3;
    x.segment<3>(3 * t[0]) = c + 0.5 * (c - fx.mesh.points[t[0]]);
    const int inverted = neo.findInvertedElement(x);
    ASSERT_GE(inverted, 0);
    EXPECT_EQ(neo.calcEnergy(x), std::numeric_limits<double>::infinity());
    Eigen::VectorXd f = Eigen::VectorXd::Zero(x.size());
    try {
        neo.addForce(x, f);
        FAIL() << "expected InvertedElementError";
    } catch (const InvertedElementError& err) {
        EXPECT_EQ(err.getElement(), inverted);
        EXPECT_LE(err.getJ(), 0);
    }
    DenseSink K(x.size());
    EXPECT_THROW(neo.addStiffness(x, K), InvertedElementError);
    EXPECT_EQ(neo.calcVonMisesStress(x)[inverted], std::numeric_limits<double>::infinity());
    EXPECT_EQ(neo.findInvertedElement(fx.X), -1);
}

TEST(ForceFields, OtherModelsStayFiniteWhenInvertedOrCollapsed) {
    Fixture fx;
    // An inverted element, then a body collapsed to a point (F = 0), onto a line and onto a plane
    // (flat elements with independent edges: the Large edge frame stays defined)
    Eigen::VectorXd inverted = fx.X;
    const Tet& t = fx.elements.getTet(5);
    inverted.segment<3>(3 * t[0]) = 2 * inverted.segment<3>(3 * t[1]) - inverted.segment<3>(3 * t[0]);
    Mat3 line = Mat3::Zero();
    line(0, 0) = 1;
    const Mat3 plane = Eigen::Vector3d(1, 1, 0).asDiagonal();
    const Eigen::VectorXd states[] = {inverted, transform(fx.X, Mat3::Zero(), Vec3(1, 1, 1)),
                                      transform(fx.X, line, Vec3::Zero()), transform(fx.X, plane, Vec3::Zero())};
    for (const auto& x : states)
        for (const auto& m : fx.models) {
            if (m.name == "NeoHookean") continue;
            SCOPED_TRACE(m.name);
            EXPECT_TRUE(std::isfinite(m.ff->calcEnergy(x)));
            EXPECT_TRUE(calcForce(*m.ff, x).allFinite());
            EXPECT_TRUE(calcStiffness(*m.ff, x).allFinite());
        }
}

TEST(TetElements, LargestDeformationChange) {
    // A homogeneous map x = A X + t has F = A in every element: against F = I the change is
    // max |A - I| exactly (to round-off); at a random state it equals the largest entry of
    // F_e - reference_e computed element by element with calcDeformationGradient.
    Fixture fx;
    Mat3 A;
    A << 1.1, 0.2, -0.05, 0.0, 0.9, 0.3, 0.1, -0.25, 1.2;
    const std::vector<Mat3> identity(fx.elements.getNumElements(), Mat3::Identity());
    EXPECT_NEAR(fx.elements.calcLargestDeformationChange(transform(fx.X, A, Vec3(1, 2, 3)), identity),
                (A - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-13);
    EXPECT_LT(fx.elements.calcLargestDeformationChange(fx.X, identity), 1e-14);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    Eigen::VectorXd x = fx.X, y = fx.X;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
        x[i] += jitter(rng);
        y[i] += jitter(rng);
    }
    std::vector<Mat3> reference;
    double expected = 0;
    for (int e = 0; e < fx.elements.getNumElements(); ++e) {
        reference.push_back(fx.elements.calcDeformationGradient(y, e));
        expected = std::max(expected, (fx.elements.calcDeformationGradient(x, e) - reference.back()).cwiseAbs().maxCoeff());
    }
    EXPECT_NEAR(fx.elements.calcLargestDeformationChange(x, reference), expected, 1e-14 * expected);
    EXPECT_THROW(fx.elements.calcLargestDeformationChange(x, std::vector<Mat3>(1)), std::invalid_argument);
}

TEST(ForceFields, LargeFallsBackToPolarWhereItsEdgeFrameDegenerates) {
    // Large takes its frame from the first edge and face; with the first edge collapsed (node 1 on
    // node 0) or the first face flat (node 2 on the line of nodes 0-1) it uses the polar rotation,
    // so its force is Polar's, while the elements around it keep the edge frame.
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)};
    const std::vector<Tet> one = {Tet{0, 1, 2, 3}};
    using Co = CorotationalTetrahedronFEM;
    const Co large(p, one, kE, kNu, Co::Method::Large), polar(p, one, kE, kNu, Co::Method::Polar);
    Eigen::VectorXd collapsedEdge(15), flatFace(15);
    collapsedEdge << 0.1, 0.2, 0, 0.1, 0.2, 0, 0.1, 1.2, 0.1, 0, 0.3, 1.1, 1, 1, 1;
    flatFace << 0, 0, 0, 1.2, 0.1, 0, 2.4, 0.2, 0, 0.1, -0.2, 0.9, 1, 1, 1;
    for (const Eigen::VectorXd& x : {collapsedEdge, flatFace}) {
        const Eigen::VectorXd fPolar = calcForce(polar, x);
        ASSERT_GT(fPolar.norm(), 0);
        EXPECT_LT((calcForce(large, x) - fPolar).norm(), 1e-12 * fPolar.norm());
    }
    // Not degenerate: the edge frame's force differs from Polar's (a shear is not a rotation)
    Eigen::VectorXd sheared(15);
    sheared << 0, 0, 0, 1, 0, 0, 0.3, 1, 0, 0, 0, 1, 1, 1, 1;
    EXPECT_GT((calcForce(large, sheared) - calcForce(polar, sheared)).norm(), 1e-3 * calcForce(polar, sheared).norm());
}

TEST(ForceFields, PolarDerivativesOnInvertedElement) {
    // Polar with det F < 0 (reflected SVD) is smooth away from s_i + s_j = 0: check derivatives
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    using Co = CorotationalTetrahedronFEM;
    const Co polar(p, {Tet{0, 1, 2, 3}}, kE, kNu, Co::Method::Polar);
    Eigen::VectorXd x(12);
    x << 0.1, 0, 0, 1.1, 0.1, 0, 0.2, 0.9, 0.1, 0.1, 0.2, -0.6;  // node 3 below the base
    ASSERT_LT(polar.getElements().calcDeformationGradient(x, 0).determinant(), 0);
    const DerivativeErrors err = checkDerivatives(polar, x, 1e-5);
    EXPECT_LT(err.force, 1e-6);
    EXPECT_LT(err.stiffness, 1e-6);
}

TEST(ForceFields, VonMisesOfUniaxialStress) {
    // F = diag(1+e, 1-nu e, 1-nu e) is uniaxial stress E e in the linear model, exactly up to the
    // round-off of F - I from positions of size |X| ~ 3 mm: ~1e-16 |X| / (e |X|) relative
    Fixture fx;
    const double e3 = 1e-3;
    const Eigen::VectorXd x3 = transform(fx.X, Vec3(1 + e3, 1 - kNu * e3, 1 - kNu * e3).asDiagonal(), Vec3::Zero());
    for (const double v : fx.models[0].ff->calcVonMisesStress(x3)) EXPECT_NEAR(v, kE * e3, 1e-11 * kE * e3);
    // The others agree to first order (relative O(e)), also after a rotation
    const double eps = 1e-6;
    Mat3 A = Vec3(1 + eps, 1 - kNu * eps, 1 - kNu * eps).asDiagonal();
    std::mt19937 rng(3);
    const Eigen::VectorXd xr = transform(fx.X, randomRotation(rng) * A, Vec3(1, 0, 0));
    for (std::size_t i = 1; i < fx.models.size(); ++i) {
        SCOPED_TRACE(fx.models[i].name);
        for (const double v : fx.models[i].ff->calcVonMisesStress(xr)) EXPECT_NEAR(v, kE * eps, 1e-4 * kE * eps);
    }
}

TEST(ForceFields, RotationOfCorotationalMethods) {
    Fixture fx;
    std::mt19937 rng(5);
    const Mat3 Q = randomRotation(rng);
    const Eigen::VectorXd x = transform(fx.X, Q, Vec3(1, 2, 3));
    using Co = CorotationalTetrahedronFEM;
    for (auto method : {Co::Method::Large, Co::Method::Polar}) {
        const Co co(fx.elements, fx.lame, method);
        for (int e = 0; e < fx.elements.getNumElements(); ++e)
            EXPECT_LT((co.calcRotation(x, e) - Q).cwiseAbs().maxCoeff(), 1e-12);
    }
}

TEST(Validation, MaterialConstants) {
    const TetMesh mesh = makeBoxMesh(Vec3(1, 1, 1), 1, 1, 1);
    const auto& p = mesh.points;
    const auto& t = mesh.tetrahedra;
    using Co = CorotationalTetrahedronFEM;
    using Hy = HyperelasticTetrahedronFEM;
    EXPECT_THROW(LinearTetrahedronFEM(p, t, 0.0, 0.3), std::invalid_argument);
    EXPECT_THROW(LinearTetrahedronFEM(p, t, -5.0, 0.3), std::invalid_argument);
    EXPECT_THROW(LinearTetrahedronFEM(p, t, std::nan(""), 0.3), std::invalid_argument);
    EXPECT_THROW(Co(p, t, 100.0, 0.5, Co::Method::Polar), std::invalid_argument);
    EXPECT_THROW(Co(p, t, 100.0, -0.1, Co::Method::Large), std::invalid_argument);
    EXPECT_THROW(Hy(p, t, Hy::Material::NeoHookean, std::vector<double>{1, 2}, 0.3), std::invalid_argument);
    std::vector<double> E(t.size(), 100.0);
    E[4] = -1;
    try {
        Hy(p, t, Hy::Material::StVenantKirchhoff, E, 0.3);
        FAIL();
    } catch (const std::invalid_argument& err) {
        EXPECT_NE(std::string(err.what()).find("element 4"), std::string::npos) << err.what();
    }
    EXPECT_NO_THROW(LinearTetrahedronFEM(p, t, 100.0, 0.0));
    // Shear/bulk: mu > 0, K >= 2 mu / 3; and the conversions agree
    EXPECT_THROW(lameFromShearBulk(0.0, 1.0, 6), std::invalid_argument);
    EXPECT_THROW(lameFromShearBulk(3.0, 1.0, 6), std::invalid_argument);
    const Lame a = lameFromYoungPoisson(kE, kNu, 1)[0];
    const Lame b = lameFromShearBulk(kE / (2 * (1 + kNu)), kE / (3 * (1 - 2 * kNu)), 1)[0];
    EXPECT_NEAR(a.mu, b.mu, 1e-12 * kE);
    EXPECT_NEAR(a.lambda, b.lambda, 1e-12 * kE);
    EXPECT_NEAR(a.bulk(), kE / (3 * (1 - 2 * kNu)), 1e-12 * kE);
}

TEST(Validation, MeshAndSizes) {
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0)};
    EXPECT_THROW(TetElements(p, {Tet{0, 1, 2, 7}}), std::invalid_argument);      // index out of range
    EXPECT_THROW(TetElements(p, {Tet{0, 2, 1, 3}}), std::invalid_argument);      // inverted
    EXPECT_THROW(TetElements(p, {Tet{0, 1, 2, 4}}), std::invalid_argument);      // flat
    EXPECT_THROW(TetElements(Eigen::VectorXd::Zero(7), {}), std::invalid_argument);
    // Rest positions as a flat vector give the same elements
    Eigen::VectorXd flat(15);
    for (int i = 0; i < 5; ++i) flat.segment<3>(3 * i) = p[i];
    const TetElements el(flat, {Tet{0, 1, 2, 3}});
    EXPECT_NEAR(el.getRest(0).volume, 1.0 / 6, 1e-15);
    const LinearTetrahedronFEM lin(el, lameFromYoungPoisson(kE, kNu, 1));
    EXPECT_THROW(lin.calcEnergy(Eigen::VectorXd::Zero(12)), std::invalid_argument);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(12);
    EXPECT_THROW(lin.addForce(flat, f), std::invalid_argument);
    // Convenience constructors from a flat vector agree with the point-list ones
    using Co = CorotationalTetrahedronFEM;
    using Hy = HyperelasticTetrahedronFEM;
    const std::vector<Tet> one = {Tet{0, 1, 2, 3}};
    Eigen::VectorXd x = flat;
    x(3) += 0.1;
    x(8) -= 0.05;
    EXPECT_EQ(LinearTetrahedronFEM(flat, one, kE, kNu).calcEnergy(x), LinearTetrahedronFEM(p, one, kE, kNu).calcEnergy(x));
    EXPECT_EQ(Co(flat, one, kE, kNu, Co::Method::Large).calcEnergy(x),
              Co(p, one, kE, kNu, Co::Method::Large).calcEnergy(x));
    EXPECT_EQ(Hy(flat, one, Hy::Material::NeoHookean, kE, kNu).calcEnergy(x),
              Hy(p, one, Hy::Material::NeoHookean, kE, kNu).calcEnergy(x));
}

}  // namespace
}  // namespace soro::fem::test
