// RigidBallDisturbance (control/RigidBallDisturbance.h): the unmodelled ball hanging from the
// plant's effector. References: the small-angle period 2 pi sqrt(L / g) of a simple pendulum, the
// static tension m g of a hanging mass, and the same plant loaded by a ConstantForceField of m g on
// the effector's node (the static answer the ball must converge to); bad attributes.
#include "ControlBeam.h"

#include "control/RigidBallDisturbance.h"
#include "softbody/MechanicalObject.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace soro;
using namespace soro::test;

namespace {

const Vec3 kGravity(0, 0, -9810);  // mm/s^2

// The plant alone (the control beam, quasi-static or dynamic, 1 g along -z) with `extra` in its
// node (a RigidBallDisturbance, a ConstantForceField, or nothing) and its tip effector at (100 5 5),
// a node of the 10 x 2 x 2 mesh.
std::string plantScene(const std::string& extra, const std::string& solver = "<StaticSolver/>") {
    return R"(<Node name="root" gravity="0 0 -9810" dt="0.03">
    <Node name="Plant">
        <MeshLoader name="loader" filename=")" +
           controlBeamMesh() + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField method="small" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        )" + solver + R"(
        <ConstraintSolver name="constraints" tolerance="1e-10"/>
        )" + extra + R"(
        <Node name="Tip">
            <MechanicalObject name="points" position="100 5 5"/>
            <PositionEffector name="tip" effectorGoal="100 5 5"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>
)";
}

// Runs `samples` samples; returns the tip position at each (0, 1, ...).
std::vector<Eigen::VectorXd> runTip(Scene& scene, Simulation& simulation, long samples) {
    std::vector<Eigen::VectorXd> tip;
    RunOptions options;
    options.samples = samples;
    options.outputDirectory = freshDirectory("ball").string();
    const Component* plant = scene.findComponent("Plant/constraints");
    options.progress = [&](const SampleInfo&, long) {
        tip.push_back(dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*plant))->getConstraintSpace().deltaE);
    };
    simulation.run(options);
    return tip;
}

std::vector<Eigen::VectorXd> runTip(const std::string& xml, long samples) {
    auto scene = Scene::loadText(xml, "ball.xml");
    Simulation simulation(*scene);
    return runTip(*scene, simulation, samples);
}

// The plant with the weight m g of a ball as a ConstantForceField on its tip node (the static
// answer the ball must converge to), `samples` samples with `solver`.
std::vector<Eigen::VectorXd> runWeightOnTip(double mass, const std::string& solver, long samples) {
    auto scene = Scene::loadText(plantScene(""), "ball.xml");
    const auto& rest = dynamic_cast<const MechanicalObject&>(*scene->findComponent("Plant/dofs")).getRestPositions();
    int tipNode = -1;
    for (int i = 0; i < static_cast<int>(rest.size() / 3); ++i)
        if ((rest.segment<3>(3 * i) - Eigen::Vector3d(100, 5, 5)).norm() < 1e-9) tipNode = i;
    if (tipNode < 0) throw std::runtime_error("the control beam has no node at its tip (100 5 5)");
    const Vec3 weight = mass * kGravity;
    return runTip(plantScene(R"(<ConstantForceField indices=")" + std::to_string(tipNode) + R"(" forces=")" + formatValue(weight.x()) + " " +
                                 formatValue(weight.y()) + " " + formatValue(weight.z()) + R"("/>)",
                             solver),
                  samples);
}

}  // namespace

// ---- The pendulum alone ----

TEST(RigidBall, FixedPivotSwingsWithTheSmallAnglePeriod) {
    // L = 100 mm, 3 degrees of swing, h = 0.1 ms: the period from the zero crossings of x over 10
    // swings against 2 pi sqrt(L / g) = 0.6344 s (the amplitude correction theta0^2 / 16 is 2e-4).
    const double length = 100, mass = 0.05, angle = 3 * M_PI / 180, h = 1e-4;
    const Vec3 pivot(1, 2, 3);
    BallState ball;
    ball.position = pivot + length * Vec3(std::sin(angle), 0, -std::cos(angle));
    std::vector<double> crossings;  // downward crossings of x = pivot x
    double t = 0, previous = ball.position.x() - pivot.x();
    while (crossings.size() < 11 && t < 20) {
        stepBall(ball, pivot, mass, length, kGravity, h);
        t += h;
        const double x = ball.position.x() - pivot.x();
        if (previous > 0 && x <= 0) crossings.push_back(t - h * x / (x - previous));
        previous = x;
    }
    ASSERT_EQ(crossings.size(), 11u);
    const double period = (crossings.back() - crossings.front()) / 10, reference = 2 * M_PI * std::sqrt(length / kGravity.norm());
    std::printf("pendulum period %.5f s, small-angle reference %.5f s (%.3f%%)\n", period, reference, 100 * (period / reference - 1));
    EXPECT_NEAR(period / reference, 1.0, 0.01);
    // The string keeps its length.
    EXPECT_NEAR((ball.position - pivot).norm(), length, 1e-9);
}

TEST(RigidBall, DampedSwingDecaysAtTheDampingRatio) {
    // zeta = 0.05, L = 100 mm, 3 degrees: successive maxima of x shrink by exp(-zeta w0 Td),
    // w0 = sqrt(g / L), Td = 2 pi / (w0 sqrt(1 - zeta^2)) (the damped linear oscillator); the
    // pivot moving at a constant velocity (a Galilean frame) changes nothing.
    const double length = 100, mass = 0.05, angle = 3 * M_PI / 180, h = 1e-4, zeta = 0.05;
    const double w0 = std::sqrt(kGravity.norm() / length), damping = 2 * zeta * w0;
    const Vec3 pivotVelocity(20, -10, 0);
    for (const Vec3& velocity : {Vec3::Zero().eval(), pivotVelocity}) {
        Vec3 pivot(1, 2, 3);
        BallState ball;
        ball.position = pivot + length * Vec3(std::sin(angle), 0, -std::cos(angle));
        ball.velocity = velocity;
        std::vector<double> maxima;
        double before = 0, previous = ball.position.x() - pivot.x(), t = 0;
        while (maxima.size() < 6 && t < 20) {
            pivot += h * velocity;
            stepBall(ball, pivot, mass, length, kGravity, h, velocity, damping);
            t += h;
            const double x = ball.position.x() - pivot.x();
            if (previous > before && previous >= x && t > 2 * h) maxima.push_back(previous);
            before = previous;
            previous = x;
        }
        ASSERT_EQ(maxima.size(), 6u);
        const double ratio = std::pow(maxima.back() / maxima.front(), 1.0 / 5);
        const double reference = std::exp(-zeta * w0 * 2 * M_PI / (w0 * std::sqrt(1 - zeta * zeta)));
        std::printf("damped swing: amplitude ratio per period %.5f, reference %.5f\n", ratio, reference);
        EXPECT_NEAR(ratio, reference, 0.005);
    }
}

TEST(RigidBall, StaticTensionIsTheWeight) {
    // Hanging still below the pivot, the pull on the pivot is m g (mN) at every step.
    const double length = 40, mass = 0.02;
    const Vec3 pivot(0, 0, 0);
    BallState ball;
    ball.position = pivot + Vec3(0, 0, -length);
    for (int s = 0; s < 1000; ++s) {
        const Vec3 pull = stepBall(ball, pivot, mass, length, kGravity, 1e-3);
        ASSERT_LT((pull - mass * kGravity).norm(), 1e-9 * mass * kGravity.norm()) << s;
    }
    EXPECT_LT((ball.position - Vec3(0, 0, -length)).norm(), 1e-9);
    EXPECT_LT(ball.velocity.norm(), 1e-9);
}

// ---- The ball on the plant ----

TEST(RigidBall, PlantSagsUnderTheBallAsUnderItsWeight) {
    // The dynamic plant (backward Euler, Rayleigh damping) under gravity; a 0.5 g ball on 50 mm of
    // string at the tip, starting still: the tip sags further, by what a ConstantForceField of
    // m g on the tip node gives (the static answer of the same model), once the ball's bounce on
    // the beam has died out. (On a quasi-static plant the ball bounces forever: nothing damps it.)
    // Measured: sag 24.1154 mm bare, 27.2372 mm with the ball, 27.2357 mm with m g on the tip node.
    const double mass = 0.0005;
    const long samples = 300;
    const std::string solver = R"(<EulerImplicitSolver rayleighMass="2" rayleighStiffness="0.05" substeps="4"/>)";
    const auto bare = runTip(plantScene("", solver), samples);
    const auto ball = runTip(plantScene(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" mass="0.0005" length="50"/>)", solver), samples);
    const auto loaded = runWeightOnTip(mass, solver, samples);
    const double sagBare = 5 - bare.back()[2], sagBall = 5 - ball.back()[2], sagLoaded = 5 - loaded.back()[2];
    std::printf("tip sag: bare %.4f mm, with the ball %.4f mm, with m g on the tip node %.4f mm\n", sagBare, sagBall, sagLoaded);
    EXPECT_GT(sagBall, sagBare + 0.5 * (sagLoaded - sagBare));
    EXPECT_NEAR(sagBall - sagBare, sagLoaded - sagBare, 0.01 * (sagLoaded - sagBare));
    EXPECT_LT((ball.back() - loaded.back()).norm(), 0.01 * (sagLoaded - sagBare));
}

TEST(RigidBall, ImplicitCouplingCarriesABallHeavierThanThePlantsTip) {
    // The same dynamic plant (10 g beam) with a 2 g and a 6 g ball, starting still. Both couplings
    // carry the 2 g ball to the static answer (the sag under m g on the tip node). The 6 g ball is
    // heavier than the beam's effective mass at the tip: the explicit coupling (its inertia a
    // sample late) keeps oscillating sample to sample (added-mass instability), the implicit one
    // (its vertical mass in the plant's step) settles. Measured: 2 g sag 36.5967 mm both
    // (static 36.5967), 6 g implicit 61.5600 (static 61.5591), last motion per sample over the
    // last 50 samples 7.6e-4 mm implicit against 0.83 mm explicit.
    const std::string solver = R"(<EulerImplicitSolver rayleighMass="2" rayleighStiffness="0.05" substeps="4"/>)";
    const long samples = 300;
    auto lastMotion = [](const std::vector<Eigen::VectorXd>& tip) {
        double largest = 0;
        for (size_t k = tip.size() - 50; k < tip.size(); ++k) largest = std::max(largest, (tip[k] - tip[k - 1]).norm());
        return largest;
    };
    for (const double mass : {0.002, 0.006}) {
        const std::string ball = R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" mass=")" + formatValue(mass) + R"(" length="50" )";
        const auto implicit = runTip(plantScene(ball + R"(coupling="implicit"/>)", solver), samples);
        const auto explicit_ = runTip(plantScene(ball + R"(coupling="explicit"/>)", solver), samples);
        const auto loaded = runWeightOnTip(mass, solver, samples);
        const double staticSag = 5 - loaded.back()[2];
        std::printf("ball %.0f g: sag implicit %.4f mm, explicit %.4f mm (static %.4f); last motion per sample implicit %.2e mm, "
                    "explicit %.2e mm\n",
                    1e3 * mass, 5 - implicit.back()[2], 5 - explicit_.back()[2], staticSag, lastMotion(implicit), lastMotion(explicit_));
        EXPECT_NEAR(5 - implicit.back()[2], staticSag, 1e-3 * staticSag) << mass;
        EXPECT_LT(lastMotion(implicit), 2e-5 * staticSag) << mass;
        if (mass < 0.004) {
            EXPECT_NEAR(5 - explicit_.back()[2], staticSag, 1e-3 * staticSag);
            EXPECT_LT(lastMotion(explicit_), 2e-5 * staticSag);
        } else {
            EXPECT_GT(lastMotion(explicit_), 100 * lastMotion(implicit));
        }
    }
}

TEST(RigidBall, StateIsRestoredByReset) {
    // A swinging ball on a dynamic plant: a rerun after reset() is identical (the ball is State).
    const std::string xml = plantScene(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" mass="0.0005" length="50" initialAngle="10"/>)",
                                       R"(<EulerImplicitSolver rayleighStiffness="0.05" substeps="4"/>)");
    auto scene = Scene::loadText(xml, "ball.xml");
    Simulation simulation(*scene);
    const auto first = runTip(*scene, simulation, 40);
    simulation.reset();
    const auto second = runTip(*scene, simulation, 40);
    ASSERT_EQ(first.size(), second.size());
    for (size_t k = 0; k < first.size(); ++k) EXPECT_EQ(first[k], second[k]) << k;
    // The swing moves the tip sideways (x), the bare plant's tip does not.
    double sway = 0;
    for (const auto& y : first) sway = std::max(sway, std::abs(y[0] - first[1][0]));
    EXPECT_GT(sway, 1e-4);
}

// ---- Bad attributes ----

TEST(RigidBall, BadInput) {
    auto expect = [](const std::string& ball, const std::string& token, const std::string& fragment) {
        expectSceneErrorAt(plantScene(ball), token, fragment);
    };
    expect(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" mass="0" length="50"/>)", "mass=",
           "RigidBallDisturbance 'ball': attribute 'mass'");
    expect(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" mass="-0.1" length="50"/>)", "mass=", "attribute 'mass'");
    expect(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" mass="0.02" length="0"/>)", "length=",
           "RigidBallDisturbance 'ball': attribute 'length'");
    expect(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" mass="0.02" length="-5"/>)", "length=", "attribute 'length'");
    expect(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" point="1"/>)", "point=", "attribute 'point'");
    expect(R"(<RigidBallDisturbance name="ball" effector="@constraints"/>)", "effector=", "attribute 'effector'");
    // The implicit coupling needs a plant with inertia (plantScene's default solver is quasi-static).
    expect(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" coupling="implicit"/>)", "coupling=",
           "RigidBallDisturbance 'ball': attribute 'coupling': \"implicit\" adds the ball's inertia to the plant's implicit step, but "
           "StaticSolver");
    expect(R"(<RigidBallDisturbance name="ball" effector="@Tip/tip" coupling="rigid"/>)", "coupling=", "attribute 'coupling'");
}
