// The SoftRobots tutorial cable robots of scenes/softrobots/ (Diamond, Trunk, cable finger), each
// quasi-static and dynamic. References:
//   - SOFA v25.06 + SoftRobots on the Diamond (../shared/data/sofa-diamond-reference/README.md):
//     its rest compliance, its first dynamic step's W, its equilibrium (effector, cable forces);
//   - a second method everywhere: the quasi-static equilibrium (Newton on f_ext + f(x) + H^T lambda
//     = 0) against the state the damped dynamic simulation (linearized implicit Euler) settles in.
// The meshes are reference data outside the repository: each test skips when its file is absent.
// Units: mm, kg, s, mN.
#include "RobotRun.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

using namespace soro;
using namespace soro::test;

namespace {

// ---- the Diamond against SOFA ----

// SOFA's figures (sofa-diamond-reference/README.md): rows and columns north, west, south, east.
const Eigen::Vector3d kSofaEffector(0.202087, -15.1829, 126.696);
const Eigen::Vector4d kSofaForces(3345.5, -415.4, 2478.0, -375.1);  // lambda/dt, mN
Eigen::Matrix4d sofaRestCompliance() {
    Eigen::Matrix4d W;
    W << 0.00853331733, 0.00153607891, -0.0031799824, 0.00124851147,  //
        0.00153607891, 0.00827800393, 0.00154933611, -0.00310316892,  //
        -0.0031799824, 0.00154933611, 0.00830897114, 0.00132050336,   //
        0.00124851147, -0.00310316892, 0.00132050336, 0.00777880356;
    return W;
}
// Euler step-1 W = dt H (M + dt^2 K)^-1 H^T (impulse units); soro's W_aa = W dt at dt = 0.1 s.
const Eigen::Vector4d kSofaStep1Diagonal(0.0714800759, 0.068399841, 0.068646997, 0.0649377616);

const char* kDiamondMesh = "softrobots-diamond/diamond.vtk";

TEST(SoftRobotsDiamond, RestComplianceMatchesSofa) {
    SKIP_WITHOUT(kDiamondMesh);
    RobotRun run("diamond_static.xml", "Diamond/constraints", 0);
    const Eigen::MatrixXd& W = run.samples.at(0).Waa;
    const Eigen::Matrix4d sofa = sofaRestCompliance();
    std::printf("rest W_aa diagonal: soro %s, SOFA %s\n", format(W.diagonal()).c_str(), format(sofa.diagonal()).c_str());
    EXPECT_LT((W - sofa).norm() / sofa.norm(), 1e-4);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(W(i, i), sofa(i, i), 1e-4 * sofa(i, i)) << i;
}

TEST(SoftRobotsDiamond, FirstDynamicStepComplianceMatchesSofa) {
    SKIP_WITHOUT(kDiamondMesh);
    RobotRun run("diamond_dynamic.xml", "Diamond/constraints", 0);
    const Eigen::VectorXd soro = run.samples.at(0).Waa.diagonal(), sofa = 0.1 * kSofaStep1Diagonal;
    std::printf("step-1 W_aa diagonal: soro %s, SOFA x dt %s\n", format(soro).c_str(), format(sofa).c_str());
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(soro[i], sofa[i], 1e-4 * sofa[i]) << i;
}

void expectSofasEquilibrium(const ConstraintSpace& s) {
    std::printf("effector %s (SOFA %s), forces %s mN (SOFA %s)\n", format(s.deltaE).c_str(), format(kSofaEffector).c_str(),
                format(s.lambda).c_str(), format(kSofaForces).c_str());
    EXPECT_LT((s.deltaE - kSofaEffector).norm(), 0.05);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.lambda[i], kSofaForces[i], 0.005 * std::abs(kSofaForces[i])) << i;
    EXPECT_NEAR(s.deltaA[0], 20, 1e-6);
}

TEST(SoftRobotsDiamond, QuasiStaticEquilibriumMatchesSofa) {
    SKIP_WITHOUT(kDiamondMesh);
    RobotRun run("diamond_static.xml", "Diamond/constraints", 22);
    expectSofasEquilibrium(run.last());
}

TEST(SoftRobotsDiamond, DynamicRunSettlesAtSofasEquilibrium) {
    // SOFA's own set-up: dt = 0.1 s, no Rayleigh damping, the north cable pulled 20 mm at once;
    // SOFA settles by step ~50 and runs 200.
    SKIP_WITHOUT(kDiamondMesh);
    RobotRun run("diamond_dynamic.xml", "Diamond/constraints", 200);
    EXPECT_LT(run.effectorMotionOverLast(20), 1e-3);
    expectSofasEquilibrium(run.last());
}

// ---- the quasi-static equilibrium against the settled dynamic one ----

// Runs the static and the dynamic variant of a robot with the same commands; the dynamic one for
// `seconds` at its scene's dt, until its effector is still; compares their effector positions.
void expectStaticAndDynamicAgree(const std::string& robot, const std::string& solver, long staticSamples, long dynamicSamples,
                                 const std::vector<AttributeOverride>& commands) {
    RobotRun quasiStatic(robot + "_static.xml", solver, staticSamples, commands);
    RobotRun dynamic(robot + "_dynamic.xml", solver, dynamicSamples, commands);
    const double still = dynamic.effectorMotionOverLast(dynamic.samples.size() / 10);
    std::printf("%s: quasi-static effector %s, dynamic %s after %ld samples (still to %.2g mm), forces %s / %s mN\n", robot.c_str(),
                format(quasiStatic.last().deltaE).c_str(), format(dynamic.last().deltaE).c_str(), dynamicSamples, still,
                format(quasiStatic.last().lambda).c_str(), format(dynamic.last().lambda).c_str());
    EXPECT_LT(still, 0.005);
    EXPECT_LT((quasiStatic.last().deltaE - dynamic.last().deltaE).norm(), 0.05);
    EXPECT_LT((quasiStatic.last().deltaA - dynamic.last().deltaA).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(SoftRobotsFinger, QuasiStaticAndDynamicEquilibriaAgree) {
    SKIP_WITHOUT("softrobots-finger/finger.vtk");
    expectStaticAndDynamicAgree("finger", "Finger/constraints", 15, 300, {});
}

TEST(SoftRobotsFinger, EveryQuasiStaticEquilibriumOfThePullIsStable) {
    // stabilityCheck="every": each sample's equilibrium checked (fem/Stability.h); the finger pulled
    // by its cable bends smoothly, so every one is stable, with the cable held (its tension inside
    // its bounds) from the first sample on.
    SKIP_WITHOUT("softrobots-finger/finger.vtk");
    RobotRun run("finger_static.xml", "Finger/constraints", 12, {{"Finger/constraints.stabilityCheck", "every"}});
    EXPECT_EQ(run.samples.at(0).stability, -1);  // the initial state is not a solve
    for (size_t k = 1; k < run.samples.size(); ++k) {
        EXPECT_EQ(run.samples[k].stability, 1) << "sample " << k;
        EXPECT_EQ(run.samples[k].unstableDirections, 0) << "sample " << k;
        EXPECT_GT(run.samples[k].lambda[0], 0) << "sample " << k;
    }
}

TEST(SoftRobotsTrunk, DynamicRunSettlesOffItsPlaneOfSymmetryWithL0At20mm) {
    // The drooping Trunk held by its cables (L0 shortened 20 mm, the others at their length) is
    // unstable to sideways buckling: SOFA's dynamic runs settle 10-26 mm off the plane x = 0 of the
    // set-up (the cables are rotated by 1.57 rad, not pi/2, so the set-up is only nearly symmetric).
    // soro's run, the tutorial's solvers, 15 s: it settles (the tip moves less than 0.05 mm over
    // its last second) with the tip 5 mm or more off that plane, and every cable within its stroke.
    SKIP_WITHOUT("softrobots-trunk/trunk.vtk");
    testing::internal::CaptureStderr();
    RobotRun run("trunk_dynamic.xml", "Trunk/constraints", 1500);
    EXPECT_EQ(testing::internal::GetCapturedStderr().find("pulls them through each other"), std::string::npos) << "no cable segment collapses";
    const ConstraintSpace& s = run.last();
    std::printf("trunk: tip %s after %zu samples (moving %.3g mm over the last second), L0 delta %.4f mm, tensions %s mN\n",
                format(s.deltaE).c_str(), run.samples.size() - 1, run.effectorMotionOverLast(100), s.deltaA[0], format(s.lambda).c_str());
    EXPECT_LT(run.effectorMotionOverLast(100), 0.05);
    EXPECT_GT(std::abs(s.deltaE[0]), 5.0);
    EXPECT_NEAR(s.deltaA[0], 20, 1e-3);
    for (Eigen::Index i = 0; i < s.lambda.size(); ++i) EXPECT_GE(s.lambda[i], -1e-9) << i;  // one-sided cables
}

TEST(SoftRobotsTrunk, PullingS2By30mmWithL1At10mmCollapsesS2sViaPointPair) {
    // S2 (a short cable) shortened 30 mm and L1 10 mm, 1 mm per sample: the tension pulls S2's via
    // points 3 and 4 (a pair 6 mm apart on the trunk's axis) into each other within 0.2 s, where
    // the cable force flips (docs/constraints.md): the run warns, naming the cable and the points.
    SKIP_WITHOUT("softrobots-trunk/trunk.vtk");
    testing::internal::CaptureStderr();
    RobotRun run("trunk_dynamic.xml", "Trunk/constraints", 25, {{"pullL0.value", "0"}, {"pullS2.value", "30"}, {"pullL1.value", "10"}});
    const std::string warnings = testing::internal::GetCapturedStderr();
    EXPECT_NE(warnings.find("CableConstraint '/Trunk/S2/cable': points 3 and 4 of MechanicalObject 'points' are "), std::string::npos)
        << warnings;
    EXPECT_NE(warnings.find("mm apart, 6 mm at rest: the tension pulls them through each other"), std::string::npos) << warnings;
    EXPECT_GT(run.last().lambda[6], 0) << "S2 is taut";
}

}  // namespace

// ---- the PneuNet finger (pneumatic: SurfacePressureConstraint) ----

const char* kPneuNetMesh = "softrobots-pneunet/pneunetCutCoarse.vtk";

TEST(SoftRobotsPneuNet, PressureRampBendsTheFingerAndInflatesTheCavity) {
    // The quasi-static ramp 0 -> 1.5 kPa over 100 samples: the pressure follows the schedule, the
    // cavity's volume grows and the tip rises monotonically; each sample's volume growth equals the
    // measured volume minus the STL's (8887.5 mm3), and W_aa (mm3/kPa) is positive.
    SKIP_WITHOUT(kPneuNetMesh);
    RobotRun run("pneunet_finger.xml", "Finger/constraints", 101);
    ASSERT_EQ(run.samples.size(), 102u);
    for (size_t k = 1; k < run.samples.size(); ++k) {
        const ConstraintSpace& s = run.samples[k];
        EXPECT_NEAR(s.lambda[0], std::min(1.5, 0.015 * static_cast<double>(k)), 1e-12) << "sample " << k;
        EXPECT_NEAR(s.deltaA[0], s.cableLength[0] - 8887.5, 1e-6) << "sample " << k;
        EXPECT_GT(s.Waa(0, 0), 0);
        if (k >= 2 && k <= 100) {
            EXPECT_GT(s.deltaA[0], run.samples[k - 1].deltaA[0]) << "sample " << k;
            EXPECT_GT(s.deltaE[0], run.samples[k - 1].deltaE[0]) << "sample " << k;
        }
    }
    std::printf("PneuNet at 1.5 kPa: tip height %.4f mm (rest 25), volume growth %.3f mm3, W_aa %.3f mm3/kPa, W_ea %.4f mm/kPa\n",
                run.last().deltaE[0], run.last().deltaA[0], run.last().Waa(0, 0), run.last().Wea(0, 0));
}

TEST(SoftRobotsPneuNet, QuasiStaticAndDynamicEquilibriaAgree) {
    // The same ramp, damped dynamics (the tutorial's Rayleigh 0.1/0.1), settled after 3 s, against
    // the quasi-static equilibrium at 1.5 kPa.
    SKIP_WITHOUT(kPneuNetMesh);
    RobotRun quasiStatic("pneunet_finger.xml", "Finger/constraints", 101);
    RobotRun dynamic("pneunet_finger_dynamic.xml", "Finger/constraints", 300);
    const double still = dynamic.effectorMotionOverLast(30);
    std::printf("PneuNet: quasi-static tip %s, dynamic %s (still to %.2g mm); volume growth %.4f / %.4f mm3\n",
                format(quasiStatic.last().deltaE).c_str(), format(dynamic.last().deltaE).c_str(), still, quasiStatic.last().deltaA[0],
                dynamic.last().deltaA[0]);
    EXPECT_LT(still, 0.005);
    EXPECT_LT((quasiStatic.last().deltaE - dynamic.last().deltaE).norm(), 0.05);
    EXPECT_LT(std::abs(quasiStatic.last().deltaA[0] - dynamic.last().deltaA[0]), 1e-3 * quasiStatic.last().deltaA[0]);
}

TEST(SoftRobotsPneuNet, ClosedLoopCorrectsThePayloadThatTheOpenLoopMisses) {
    // pneunet_cpc.xml / pneunet_opc.xml: the fingertip driven 4 mm up by its pressure on a plant
    // that carries an unmodelled 30 mN payload, in closed loop (the measured tip) and in open loop
    // (the observer's tip), with Eq. 18 (force mode: pressure increments; the pump gets W_aa dp,
    // Eq. 8). With one actuator and one row Eq. 23 (displacement mode) is the same law:
    // -mu J^+ e = -mu W_aa W_ea^+ e (the runs agree to 1e-13 mm). Then the same on a plant 30 %
    // softer as well (E 350 kPa, its stiff layer 1050 kPa). The plant's own tip (no sensor noise) over the last 0.2 s.
    SKIP_WITHOUT(kPneuNetMesh);
    const double goal = 29;
    auto finalError = [&](const std::string& scene, const std::vector<AttributeOverride>& plant) {
        RobotRun run(scene, "Plant/constraints", 150, plant);
        double worst = 0;
        for (size_t k = run.samples.size() - 20; k < run.samples.size(); ++k) worst = std::max(worst, std::abs(run.samples[k].deltaE[0] - goal));
        return worst;
    };
    for (const auto& plant : {std::vector<AttributeOverride>{}, std::vector<AttributeOverride>{{"Plant/fem.youngModulus", "350"}, {"Plant/StiffLayer/fem.youngModulus", "1050"}}}) {
        const char* which = plant.empty() ? "payload" : "payload, 30 % softer";
        const double closed = finalError("pneunet_cpc.xml", plant), open = finalError("pneunet_opc.xml", plant);
        std::printf("PneuNet tip error over the last 0.2 s (%s): closed loop %.4f mm, open loop %.4f mm (ratio %.1f)\n", which, closed,
                    open, open / closed);
        EXPECT_GT(open, 1.0) << which << ": the plant's difference makes the open loop miss";
        EXPECT_LT(closed, 0.2) << which << ": within a few sensor sigmas (0.05 mm)";
        EXPECT_GT(open, 3 * closed) << which;
    }
}
