// Derivative checks of every tetrahedral force field (DerivativeCheck.h): forces are minus the
// gradient of the energy and the stiffness is the derivative of minus the forces, at random
// deformed states with large rigid rotations.
#include "DerivativeCheck.h"
#include "Models.h"
#include "fem/BoxMesh.h"

#include <algorithm>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>

namespace soro::fem::test {
namespace {

using Fixture = GradedBox;  // Models.h

class Derivatives : public ::testing::TestWithParam<int> {};

TEST_P(Derivatives, ForceIsMinusEnergyGradientAndStiffnessIsForceDerivative) {
    Fixture fx;
    const NamedModel model = makeAllModels(fx.elements, fx.lame)[GetParam()];
    SCOPED_TRACE(model.name);
    const Eigen::VectorXd X = fx.elements.getRestVector();
    std::mt19937 rng(1234 + GetParam());
    const double h = 1e-5;  // mm, against cells of 1 mm
    for (int trial = 0; trial < 5; ++trial) {
        // Perturbations up to 0.15 mm on 1 mm cells (strains ~ 0.2), rotated by a random rotation
        const Eigen::VectorXd x = randomDeformedState(X, 0.15, rng);
        for (int e = 0; e < fx.elements.getNumElements(); ++e)
            ASSERT_GT(fx.elements.calcDeformationGradient(x, e).determinant(), 0.2);
        const DerivativeErrors err = checkDerivatives(*model.ff, x, h);
        EXPECT_LT(err.force, 1e-6) << "trial " << trial;
        EXPECT_LT(err.stiffness, 1e-6) << "trial " << trial;
        EXPECT_LT(err.symmetry, 1e-10) << "trial " << trial;
    }
}

// addForceAndStiffness (one pass, shared per-element work) gives what addForce and addStiffness
// give separately, to round-off, at moderate and at large strain.
TEST_P(Derivatives, ForceAndStiffnessInOnePassEqualTheSeparatePasses) {
    Fixture fx;
    const NamedModel model = makeAllModels(fx.elements, fx.lame)[GetParam()];
    SCOPED_TRACE(model.name);
    const Eigen::VectorXd X = fx.elements.getRestVector();
    std::mt19937 rng(4321 + GetParam());
    for (double amplitude : {0.05, 0.15}) {
        const Eigen::VectorXd x = randomDeformedState(X, amplitude, rng);
        Eigen::VectorXd f = Eigen::VectorXd::Zero(x.size());
        DenseSink K(x.size());
        model.ff->addForceAndStiffness(x, f, K);
        const Eigen::VectorXd fSeparate = calcForce(*model.ff, x);
        const Eigen::MatrixXd KSeparate = calcStiffness(*model.ff, x);
        EXPECT_LE((f - fSeparate).norm(), 1e-12 * fSeparate.norm()) << "amplitude " << amplitude;
        EXPECT_LE((K.K - KSeparate).norm(), 1e-12 * KSeparate.norm()) << "amplitude " << amplitude;
    }
}

std::string modelName(const ::testing::TestParamInfo<int>& info) {
    static const char* names[] = {"Linear", "CorotationalLarge", "CorotationalPolar", "NeoHookean",
                                  "StVenantKirchhoff"};
    return names[info.param];
}

INSTANTIATE_TEST_SUITE_P(AllModels, Derivatives, ::testing::Range(0, 5), modelName);

// Strongly compressed and sheared states (J ~ 0.3 .. 0.6) where the rotation terms dominate.
TEST(DerivativesLargeStrain, CorotationalAndHyperelasticUnderLargeStrain) {
    Fixture fx;
    const auto models = makeAllModels(fx.elements, fx.lame);
    const Eigen::VectorXd X = fx.elements.getRestVector();
    std::mt19937 rng(99);
    Mat3 A;
    A << 0.7, 0.4, -0.1, 0.05, 0.6, 0.3, -0.2, 0.1, 0.8;  // homogeneous shear + compression
    Eigen::VectorXd x = randomDeformedState(X, 0.05, rng);
    for (Eigen::Index i = 0; i < x.size() / 3; ++i) x.segment<3>(3 * i) = A * x.segment<3>(3 * i);
    for (const auto& m : models) {
        SCOPED_TRACE(m.name);
        const DerivativeErrors err = checkDerivatives(*m.ff, x, 1e-5);
        EXPECT_LT(err.force, 1e-6);
        EXPECT_LT(err.stiffness, 1e-6);
        EXPECT_LT(err.symmetry, 1e-10);
    }
}

}  // namespace
}  // namespace soro::fem::test

namespace soro::fem::test {
namespace {

// Exposes the per-element stiffness paths of the corotational field: the closed-form 12x12 block
// (what addStiffness uses) and the contraction of the 9x9 tangent dP/dF (forward-mode AD for
// Large, the rotation-derivative formula for Polar), which must agree to round-off.
class CorotationalProbe : public CorotationalTetrahedronFEM {
public:
    using CorotationalTetrahedronFEM::CorotationalTetrahedronFEM;
    Mat12 direct(int e, const Mat3& F) const {
        Mat12 Ke;
        calcElementStiffnessMatrix(e, F, Ke);
        return Ke;
    }
    Mat12 contracted(int e, const Mat3& F) const {
        Mat12 Ke;
        getElements().calcElementStiffness(e, calcTangent(e, F), Ke);
        return Ke;
    }
};

TEST(DerivativesClosedForm, CorotationalBlocksEqualTangentContraction) {
    Fixture fx;
    std::mt19937 rng(4321);
    std::normal_distribution<double> n(0, 1);
    for (auto method : {CorotationalTetrahedronFEM::Method::Polar, CorotationalTetrahedronFEM::Method::Large}) {
        const CorotationalProbe probe(fx.elements, fx.lame, method);
        double worst = 0;
        for (int trial = 0; trial < 200; ++trial) {
            // F = Q (I + D), |D| from 0.01 (near rest) to 0.5 (strong shear/compression); some
            // trials reflected (det F < 0: Polar's SVD path, Large's edge frame)
            const double amp = trial < 100 ? 0.01 * (1 + trial % 50) : 0.5;
            Mat3 D;
            for (int k = 0; k < 9; ++k) D(k) = amp * n(rng);
            Mat3 F = randomRotation(rng) * (Mat3::Identity() + D);
            if (trial % 10 == 9) F.col(0) = -F.col(0);
            const int e = trial % fx.elements.getNumElements();
            const Mat12 A = probe.direct(e, F), B = probe.contracted(e, F);
            const double err = (A - B).cwiseAbs().maxCoeff() / B.cwiseAbs().maxCoeff();
            worst = std::max(worst, err);
            EXPECT_LT(err, 1e-10) << "trial " << trial;
            EXPECT_LT((A - A.transpose()).cwiseAbs().maxCoeff(), 1e-12 * B.cwiseAbs().maxCoeff());
        }
        RecordProperty(method == CorotationalTetrahedronFEM::Method::Polar ? "polar_worst" : "large_worst",
                       std::to_string(worst));
        std::printf("closed form vs contracted tangent (%s): worst relative difference %.3g\n",
                    method == CorotationalTetrahedronFEM::Method::Polar ? "Polar" : "Large", worst);
    }
}

}  // namespace
}  // namespace soro::fem::test
