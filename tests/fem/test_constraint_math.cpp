// The constraint-space numerics against independent computations: the compliance Y, W_aa, W_ea
// and the Newton correction z against a dense inverse (also with the cables' geometric stiffness,
// against the dense inverse of K + J^T G J rather than Woodbury), the point compliance of factor
// reuse against the compliance of the full rows, the pseudo-inverse against the Moore-Penrose
// identities and A^T (A A^T)^-1, and the actuation problem against its KKT conditions.
#include "fem/Actuation.h"
#include "fem/Compliance.h"
#include "fem/PseudoInverse.h"
#include "test_sparse_helpers.h"

#include <gtest/gtest.h>

#include <limits>

namespace soro::fem::test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return uniform(rng); });
}

double relativeError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).norm() / B.norm(); }

// A random SPD operator on a clamped 3 x 1 x 1 box, factored, with its dense copy.
struct Operator {
    TetMesh mesh = makeBoxMesh(Vec3(30, 10, 10), 3, 1, 1);
    std::vector<int> fixed = clampedDofsAtXZero(mesh);
    SparseAssembler A{static_cast<int>(mesh.points.size()), mesh.tetrahedra, fixed};
    Eigen::MatrixXd dense;
    Eigen::MatrixXd freeProjection;  // identity on the free DOFs, zero on the fixed ones
    CholmodSolver factor;
    Operator() {
        const std::vector<Mat12> blocks = randomSpdBlocks(mesh.tetrahedra.size(), 7);
        assembleBlocks(A, mesh.tetrahedra, blocks);
        dense = denseAssembly(static_cast<int>(mesh.points.size()), mesh.tetrahedra, blocks, fixed);
        freeProjection = Eigen::MatrixXd::Identity(A.size(), A.size());
        for (int d : fixed) freeProjection(d, d) = 0;
        factor.factorize(A);
    }
    int size() const { return A.size(); }
    // The solve of the operator as CHOLMOD makes it: right-hand sides read as 0 on the fixed DOFs.
    Eigen::MatrixXd denseSolve(const Eigen::MatrixXd& B) const { return dense.inverse() * (freeProjection * B); }
};

TEST(Compliance, MatchesTheDenseInverse) {
    Operator K;
    const Eigen::MatrixXd Ha = randomMatrix(2, K.size(), 1), He = randomMatrix(3, K.size(), 2);
    const Eigen::VectorXd r = randomMatrix(K.size(), 1, 3);
    const Compliance c = calcCompliance(K.factor, Ha, He, &r);
    const Eigen::MatrixXd Y = K.denseSolve(Ha.transpose());
    EXPECT_LT(relativeError(c.Y, Y), 1e-10);
    EXPECT_LT(relativeError(c.Waa, Ha * Y), 1e-10);
    EXPECT_LT(relativeError(c.Wea, He * Y), 1e-10);
    EXPECT_LT(relativeError(c.z, K.denseSolve(r)), 1e-10);
    EXPECT_LT((c.Waa - c.Waa.transpose()).norm(), 1e-12 * c.Waa.norm());
    // Without a residual: no z.
    EXPECT_EQ(calcCompliance(K.factor, Ha, He).z.size(), 0);
    EXPECT_THROW(calcCompliance(K.factor, Ha, randomMatrix(3, K.size() - 1, 2)), std::invalid_argument);
}

TEST(Compliance, GeometricStiffnessMatchesTheDenseInverseOfTheSum) {
    Operator K;
    const Eigen::MatrixXd Ha = randomMatrix(2, K.size(), 4), He = randomMatrix(3, K.size(), 5);
    const Eigen::VectorXd r = randomMatrix(K.size(), 1, 6);
    const Eigen::MatrixXd J = randomMatrix(6, K.size(), 7);
    const Eigen::MatrixXd R = randomMatrix(6, 6, 8);
    // G symmetric, indefinite like a cable's lambda d2L/dp2 can be, small enough to keep K + J^T G J SPD.
    const Eigen::MatrixXd G = 0.05 * (R + R.transpose());
    const Compliance c = calcCompliance(K.factor, Ha, He, &r, J, G);
    // Independent: the dense sum on the free DOFs, inverted.
    const Eigen::MatrixXd Jf = J * K.freeProjection;
    const Eigen::MatrixXd sum = K.dense + Jf.transpose() * G * Jf;
    const Eigen::MatrixXd Y = sum.inverse() * (K.freeProjection * Ha.transpose());
    EXPECT_LT(relativeError(c.Y, Y), 1e-9);
    EXPECT_LT(relativeError(c.Waa, Ha * Y), 1e-9);
    EXPECT_LT(relativeError(c.Wea, He * Y), 1e-9);
    EXPECT_LT(relativeError(c.z, sum.inverse() * (K.freeProjection * r)), 1e-9);
}

TEST(Compliance, PointComplianceMatchesTheFullRows) {
    Operator K;
    // P = 4 points: J_P (12 x 3n) fixed, h_a (2 x 12) and h_e (3 x 12) on the points.
    const Eigen::MatrixXd JP = randomMatrix(12, K.size(), 9);
    const Eigen::MatrixXd ha = randomMatrix(2, 12, 10), he = randomMatrix(3, 12, 11);
    const PointCompliance p = calcPointCompliance(K.factor, JP.transpose());
    EXPECT_EQ((p.C - p.C.transpose()).norm(), 0.0);
    Eigen::MatrixXd Waa, Wea;
    calcPointW(p.C, ha, he, Waa, Wea);
    const Compliance full = calcCompliance(K.factor, ha * JP, he * JP);
    EXPECT_LT(relativeError(Waa, full.Waa), 1e-10);
    EXPECT_LT(relativeError(Wea, full.Wea), 1e-10);
    // Y dlambda = Z (h_a^T dlambda).
    const Eigen::VectorXd dLambda = Eigen::Vector2d(0.3, -1.2);
    EXPECT_LT(relativeError(p.Z * (ha.transpose() * dLambda), full.Y * dLambda), 1e-10);
    EXPECT_THROW(calcPointW(p.C, randomMatrix(2, 9, 1), he, Waa, Wea), std::invalid_argument);
}

TEST(Compliance, RelativeDifference) {
    const Eigen::Matrix2d B = Eigen::Matrix2d::Identity();
    EXPECT_DOUBLE_EQ(relativeDifference(2 * B, B), 1.0);
    EXPECT_FALSE(std::isfinite(relativeDifference(B, Eigen::Matrix2d::Zero())));
}

// The four Moore-Penrose identities.
void expectMoorePenrose(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P) {
    const double scale = A.norm() * P.norm();
    EXPECT_LT((A * P * A - A).norm(), 1e-12 * scale * A.norm());
    EXPECT_LT((P * A * P - P).norm(), 1e-12 * scale * P.norm());
    EXPECT_LT((A * P - (A * P).transpose()).norm(), 1e-12 * scale);
    EXPECT_LT((P * A - (P * A).transpose()).norm(), 1e-12 * scale);
}

TEST(PseudoInverse, SatisfiesTheMoorePenroseIdentities) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const Eigen::MatrixXd wide = randomMatrix(3, 4, seed), tall = randomMatrix(5, 2, seed + 10);
        const Eigen::MatrixXd rank2 = randomMatrix(3, 2, seed + 20) * randomMatrix(2, 4, seed + 30);
        for (const Eigen::MatrixXd& A : {wide, tall, rank2}) {
            const Eigen::MatrixXd P = calcPseudoInverse(A);
            ASSERT_EQ(P.rows(), A.cols());
            ASSERT_EQ(P.cols(), A.rows());
            expectMoorePenrose(A, P);
        }
        // Full row rank: A^T (A A^T)^-1 (Sec. II.B); SPD: the inverse.
        EXPECT_LT(relativeError(calcPseudoInverse(wide), wide.transpose() * (wide * wide.transpose()).inverse()), 1e-12);
        const Eigen::MatrixXd spd = wide * wide.transpose() + Eigen::MatrixXd::Identity(3, 3);
        EXPECT_LT(relativeError(calcPseudoInverse(spd), spd.inverse()), 1e-12);
    }
}

TEST(PseudoInverse, DropsSmallSingularValuesAndChecksItsTolerance) {
    // diag(1, 1e-12): the second singular value is dropped at the default tolerance, kept at 0.
    const Eigen::Matrix2d A = Eigen::Vector2d(1.0, 1e-12).asDiagonal();
    EXPECT_LT((calcPseudoInverse(A) - Eigen::Matrix2d(Eigen::Vector2d(1.0, 0.0).asDiagonal())).norm(), 1e-15);
    EXPECT_NEAR(calcPseudoInverse(A, 0.0)(1, 1), 1e12, 1e-3);
    EXPECT_EQ(calcPseudoInverse(Eigen::MatrixXd::Zero(2, 3)).norm(), 0.0);
    const Eigen::MatrixXd empty = calcPseudoInverse(Eigen::MatrixXd(0, 3));
    EXPECT_EQ(empty.rows(), 3);
    EXPECT_EQ(empty.cols(), 0);
    EXPECT_THROW(calcPseudoInverse(A, -1.0), std::invalid_argument);
    EXPECT_THROW(calcPseudoInverse(A, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

ActuatorLimits limits(double minForce, double maxForce, double minDisp = -kInf, double maxDisp = kInf, double variation = kInf) {
    return {minForce, maxForce, minDisp, maxDisp, variation};
}

TEST(Actuation, ClampsDisplacementTargets) {
    EXPECT_EQ(clampDisplacementTarget(3.0, limits(0, kInf, -1, 2), 0.0), 2.0);
    EXPECT_EQ(clampDisplacementTarget(-3.0, limits(0, kInf, -1, 2), 0.0), -1.0);
    EXPECT_EQ(clampDisplacementTarget(1.5, limits(0, kInf, -1, 2, 0.25), 1.0), 1.25);
    EXPECT_EQ(clampDisplacementTarget(0.5, limits(0, kInf, -1, 2, 0.25), 1.0), 0.75);
    EXPECT_EQ(clampDisplacementTarget(1.1, limits(0, kInf, -1, 2, 0.25), 1.0), 1.1);
}

// The KKT conditions of the actuation problem, in cable terms: delta_a(lambda) = delta_a_free +
// W_aa (lambda - lambda_prev); a target is met with the tension inside its bounds, or the tension
// is at minForce with delta_a >= target (slack) or at maxForce with delta_a <= target; a force is
// its clamped value.
TEST(Actuation, MeetsTheCableConditions) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        const Eigen::MatrixXd R = randomMatrix(4, 4, seed);
        const Eigen::MatrixXd W = R * R.transpose() + 0.2 * Eigen::MatrixXd::Identity(4, 4);
        const Eigen::VectorXd deltaAFree = randomMatrix(4, 1, seed + 100), lambdaPrev = 2 * randomMatrix(4, 1, seed + 200).cwiseAbs();
        const Eigen::VectorXd deltaAPrev = Eigen::VectorXd::Zero(4);
        const std::vector<ActuatorCommand> commands = {{ActuatorCommand::Kind::Displacement, 0.8},
                                                       {ActuatorCommand::Kind::Displacement, -0.6},
                                                       {ActuatorCommand::Kind::Force, 5.0},
                                                       {ActuatorCommand::Kind::Displacement, 2.0}};
        const std::vector<ActuatorLimits> bounds = {limits(0, kInf), limits(0, 3.0), limits(0, 4.0), limits(-kInf, kInf, -kInf, 1.5)};
        const ActuationProblem problem = setUpActuation(W, deltaAFree, lambdaPrev, deltaAPrev, commands, bounds);
        EXPECT_FALSE(findDependentTargets(W, problem).dependent);
        const Actuation a = solveActuation(W, problem, lambdaPrev);
        ASSERT_TRUE(a.qp.converged);
        const Eigen::VectorXd deltaA = deltaAFree + W * (a.lambda - lambdaPrev);
        const double targets[4] = {0.8, -0.6, 0.0, 1.5};  // the last clamped to maxDisplacement
        for (int i : {0, 1, 3}) {
            const ActuatorLimits& l = bounds[static_cast<size_t>(i)];
            const double error = deltaA[i] - targets[i];
            ASSERT_GE(a.lambda[i], l.minForce - 1e-12);
            ASSERT_LE(a.lambda[i], l.maxForce + 1e-12);
            if (a.lambda[i] == l.minForce) EXPECT_GE(error, -1e-10) << "seed " << seed << " actuator " << i;
            else if (a.lambda[i] == l.maxForce) EXPECT_LE(error, 1e-10) << "seed " << seed << " actuator " << i;
            else EXPECT_NEAR(error, 0.0, 1e-10) << "seed " << seed << " actuator " << i;
            const bool atBound = a.lambda[i] == l.minForce || a.lambda[i] == l.maxForce;
            EXPECT_EQ(a.saturated[static_cast<size_t>(i)], atBound || i == 3);
        }
        // The force, clamped to maxForce, is saturated.
        EXPECT_EQ(a.lambda[2], 4.0);
        EXPECT_TRUE(a.saturated[2]);
        EXPECT_TRUE(problem.clamped[3]);
    }
}

TEST(Actuation, HeldForcesKeepTheLastTension) {
    const Eigen::MatrixXd W = Eigen::Matrix2d::Identity();
    const ActuationProblem problem = setUpActuation(W, Eigen::Vector2d(0, 0), Eigen::Vector2d(2.5, 7.0), Eigen::Vector2d(0, 0),
                                                    {{ActuatorCommand::Kind::HoldForce, 0}, {ActuatorCommand::Kind::HoldForce, 0}},
                                                    {limits(0, kInf), limits(0, 6.0)});
    const Actuation a = solveActuation(W, problem, Eigen::Vector2d(2.5, 7.0));
    EXPECT_EQ(a.lambda, Eigen::Vector2d(2.5, 6.0));
    EXPECT_FALSE(a.saturated[0]);
    EXPECT_TRUE(a.saturated[1]);
    EXPECT_THROW(setUpActuation(W, Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), {{}}, {limits(0, 1)}),
                 std::invalid_argument);
}

TEST(Actuation, FindsDependentAndIndefiniteTargets) {
    // Cables 0 and 2 along the same row: W_aa singular on them; cable 1 imposed a force (not driven).
    const Eigen::MatrixXd H = (Eigen::MatrixXd(3, 4) << 1, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0, 1).finished();
    const Eigen::MatrixXd W = H * H.transpose();
    const std::vector<ActuatorCommand> commands = {{ActuatorCommand::Kind::Displacement, 0.1},
                                                   {ActuatorCommand::Kind::Force, 1.0},
                                                   {ActuatorCommand::Kind::Displacement, 0.1}};
    const std::vector<ActuatorLimits> bounds(3, limits(0, kInf));
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    TargetDependence d = findDependentTargets(W, setUpActuation(W, zero, zero, zero, commands, bounds));
    EXPECT_TRUE(d.dependent);
    EXPECT_FALSE(d.indefinite);
    EXPECT_EQ(d.along, (std::vector<int>{0, 2}));
    // Only one of them driven: independent.
    std::vector<ActuatorCommand> one = commands;
    one[2] = {ActuatorCommand::Kind::HoldForce, 0};
    EXPECT_FALSE(findDependentTargets(W, setUpActuation(W, zero, zero, zero, one, bounds)).dependent);
    // Indefinite: a negative eigenvalue.
    const Eigen::Matrix3d indefinite = Eigen::Vector3d(1.0, 0.5, -0.2).asDiagonal();
    d = findDependentTargets(indefinite, setUpActuation(indefinite, zero, zero, zero, commands, bounds));
    EXPECT_TRUE(d.dependent);
    EXPECT_TRUE(d.indefinite);
    EXPECT_NEAR(d.smallest, -0.2, 1e-15);
    EXPECT_EQ(d.along, (std::vector<int>{2}));
}

}  // namespace
}  // namespace soro::fem::test
