// Rigid-body scenes against analytic references: the small-angle pendulum period, energy
// conservation of the double pendulum, a mass on a spring, free fall, prescribed motion; and the
// run loop: reset and rerun are bit-identical, several scenes share a process without interfering.
#include "../core/SceneTestUtil.h"
#include "CsvTable.h"

#include "solver/Simulation.h"

#include <cmath>
#include <functional>
#include <thread>

using namespace soro;
using namespace soro::test;

namespace {

// Runs a scene and returns its output directory.
std::filesystem::path runScene(Scene& scene, const std::string& name, double duration) {
    auto dir = freshDirectory(name);
    Simulation simulation(scene);
    RunOptions options;
    options.duration = duration;
    options.outputDirectory = dir.string();
    simulation.run(options);
    return dir;
}

// Times at which x crosses zero going down, linearly interpolated between samples.
std::vector<double> downwardZeroCrossings(const std::vector<double>& t, const std::vector<double>& x) {
    std::vector<double> crossings;
    for (size_t i = 1; i < x.size(); ++i)
        if (x[i - 1] > 0 && x[i] <= 0) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]));
    return crossings;
}

}  // namespace

TEST(Dynamics, SmallAnglePendulumPeriod) {
    // Reference: T = 2 pi sqrt(L/g); at 1 degree the finite-amplitude correction is 2e-5.
    SceneOptions options;
    options.overrides = {{"Pendulum/hinge.angle", "1"}, {"root.dt", "0.001"}};
    auto scene = Scene::loadFile(scenePath("pendulum.xml"), options);
    auto csv = readCsv((runScene(*scene, "pendulum-period", 10.0) / "pendulum.csv").string());
    auto crossings = downwardZeroCrossings(csv.values("time"), csv.values("bob.x"));
    ASSERT_GE(crossings.size(), 5u);
    double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
    double expected = 2 * M_PI * std::sqrt(500.0 / 9810.0);
    double error = std::abs(period - expected) / expected;
    RecordProperty("period_relative_error", std::to_string(error));
    std::printf("pendulum period %.6f s, analytic %.6f s, relative error %.2e\n", period, expected, error);
    EXPECT_LT(error, 2e-3);
}

TEST(Dynamics, DoublePendulumConservesEnergy) {
    SceneOptions options;
    options.overrides = {{"MultibodyIntegrator.accuracy", "1e-10"}};
    auto scene = Scene::loadFile(scenePath("double_pendulum.xml"), options);
    auto csv = readCsv((runScene(*scene, "double-pendulum-energy", 10.0) / "double_pendulum.csv").string());
    auto energy = csv.values("energy.total");
    ASSERT_EQ(energy.size(), 1001u);
    ASSERT_GT(std::abs(energy[0]), 1e3);
    double drift = 0;
    for (double e : energy) drift = std::max(drift, std::abs(e - energy[0]) / std::abs(energy[0]));
    std::printf("double pendulum: max relative energy drift over 10 s = %.2e\n", drift);
    EXPECT_LT(drift, 1e-6);
    // The motion is not trivial: kinetic energy reaches a sizeable part of the total.
    auto kinetic = csv.values("energy.kinetic");
    EXPECT_GT(*std::max_element(kinetic.begin(), kinetic.end()), 0.1 * std::abs(energy[0]));
}

TEST(Dynamics, MassOnSpringOscillatesAtSqrtKOverM) {
    // A 2 kg slider on a 50 mN/mm spring, no gravity: x(t) = x0 cos(sqrt(k/m) t).
    auto scene = Scene::loadText(R"(<Node name="root" gravity="0 0 0" dt="0.001">
    <MultibodyIntegrator accuracy="1e-10"/>
    <RigidBody name="cart" mass="2" inertia="1 1 1"/>
    <SliderJoint name="rail" child="@cart" axis="1 0 0" position="10"/>
    <SpringDamper name="spring" body1="@cart" stiffness="50" restLength="0"/>
    <WriteState/>
</Node>)",
                                 "spring.xml");
    auto csv = readCsv((runScene(*scene, "spring", 1.0) / "state.csv").string());
    auto t = csv.values("time");
    auto x = csv.values("cart.x");
    double w = std::sqrt(50.0 / 2.0);
    double worst = 0;
    for (size_t i = 0; i < t.size(); ++i) worst = std::max(worst, std::abs(x[i] - 10 * std::cos(w * t[i])));
    EXPECT_LT(worst, 1e-6 * 10);
}

TEST(Dynamics, FreeBodyFallsAlongAParabola) {
    auto scene = Scene::loadText(R"(<Node name="root" gravity="0 0 -9810" dt="0.01">
    <MultibodyIntegrator accuracy="1e-10"/>
    <RigidBody name="ball" shape="sphere" radius="10" density="1e-6" position="0 0 100" orientation="0 0 30"
               velocity="100 0 500" angularVelocity="0 0 90"/>
    <FreeJoint name="free" child="@ball"/>
    <WriteState/>
</Node>)",
                                 "fall.xml");
    auto csv = readCsv((runScene(*scene, "fall", 0.5) / "state.csv").string());
    const auto& last = csv.rows.back();
    double t = last[csv.column("time")];
    EXPECT_NEAR(t, 0.5, 1e-12);
    EXPECT_NEAR(last[csv.column("ball.x")], 100 * t, 1e-6);
    EXPECT_NEAR(last[csv.column("ball.z")], 100 + 500 * t - 0.5 * 9810 * t * t, 1e-6);
    EXPECT_NEAR(last[csv.column("ball.wz")], M_PI / 2, 1e-9);
    // Orientation: 30 degrees plus 90 deg/s * 0.5 s = 75 degrees about z.
    EXPECT_NEAR(last[csv.column("ball.qw")], std::cos(75.0 / 2 * M_PI / 180), 1e-9);
}

TEST(Dynamics, PrescribedMotionFollowsItsFunction) {
    // A pivot driven along x by 20 sin(2 pi t) + 5 t; a pendulum hangs from it (the set-up used
    // later to hang a ball from a moving effector).
    auto scene = Scene::loadText(R"(<Node name="root" gravity="0 0 -9810" dt="0.01">
    <RigidBody name="pivot" mass="0.01" inertia="1 1 1"/>
    <TranslationJoint name="carriage" child="@pivot"/>
    <PrescribedMotion name="drive" joint="@carriage" amplitude="20 0 0" slope="5 0 0" frequency="1"/>
    <RigidBody name="bob" mass="1" position="0 0 -200"/>
    <PinJoint name="hinge" parent="@pivot" child="@bob" location="0 0 200" axis="0 1 0"/>
    <WriteState/>
</Node>)",
                                 "prescribed.xml");
    auto csv = readCsv((runScene(*scene, "prescribed", 1.0) / "state.csv").string());
    auto t = csv.values("time");
    auto x = csv.values("pivot.x");
    auto vx = csv.values("pivot.vx");
    for (size_t i = 0; i < t.size(); ++i) {
        EXPECT_NEAR(x[i], 20 * std::sin(2 * M_PI * t[i]) + 5 * t[i], 1e-9);
        EXPECT_NEAR(vx[i], 40 * M_PI * std::cos(2 * M_PI * t[i]) + 5, 1e-7);
    }
    // The bob is swung by the moving pivot.
    auto bx = csv.values("bob.x");
    EXPECT_GT(std::abs(bx.back() - x.back()), 1.0);
}

TEST(Dynamics, WriteStateEveryNSamples) {
    SceneOptions options;
    options.overrides = {{"state.every", "10"}};
    auto scene = Scene::loadFile(scenePath("pendulum.xml"), options);
    auto csv = readCsv((runScene(*scene, "every", 1.0) / "pendulum.csv").string());
    ASSERT_EQ(csv.rows.size(), 11u);  // t = 0, 0.1, ..., 1.0
    EXPECT_NEAR(csv.rows[3][0], 0.3, 1e-12);
    EXPECT_EQ(csv.header.front(), "time");
    EXPECT_EQ(csv.header[1], "bob.x");
}

TEST(Run, ResetAndRerunAreBitIdentical) {
    auto scene = Scene::loadFile(scenePath("double_pendulum.xml"));
    Simulation simulation(*scene);
    RunOptions options;
    options.duration = 2.0;
    auto first = freshDirectory("rerun-1"), second = freshDirectory("rerun-2");
    options.outputDirectory = first.string();
    simulation.run(options);
    simulation.reset();
    options.outputDirectory = second.string();
    simulation.run(options);
    std::string a = readFile(first / "double_pendulum.csv"), b = readFile(second / "double_pendulum.csv");
    EXPECT_GT(a.size(), 1000u);
    EXPECT_TRUE(a == b);
}

TEST(Run, CopiedStateRestoresTheRun) {
    // Step, copy the State, step, restore the copy, step again: both continuations are identical.
    auto scene = Scene::loadFile(scenePath("double_pendulum.xml"));
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 50;
    options.outputDirectory = freshDirectory("copy-state").string();
    simulation.run(options);
    SimTK::State saved = simulation.getState();
    simulation.run(options);
    SimTK::Vector q1 = simulation.getState().getQ(), u1 = simulation.getState().getU();
    EXPECT_NEAR(simulation.getState().getTime(), 1.0, 1e-12);
    simulation.setState(saved);
    simulation.run(options);
    SimTK::Vector q2 = simulation.getState().getQ(), u2 = simulation.getState().getU();
    for (int i = 0; i < q1.size(); ++i) EXPECT_EQ(q1[i], q2[i]);
    for (int i = 0; i < u1.size(); ++i) EXPECT_EQ(u1[i], u2[i]);
}

TEST(Run, TwoScenesInOneProcessDoNotInterfere) {
    // Reference: scene A alone, run in two halves (each run restarts the integrator, so the halves
    // are compared with halves).
    auto runHalves = [](Simulation& sim, const std::string& tag, const std::function<void()>& between) {
        RunOptions half;
        half.samples = 50;
        half.outputDirectory = freshDirectory(tag + "-1").string();
        sim.run(half);
        between();
        half.outputDirectory = freshDirectory(tag + "-2").string();
        sim.run(half);
        return readFile(std::filesystem::path(half.outputDirectory) / "double_pendulum.csv");
    };
    auto alone = Scene::loadFile(scenePath("double_pendulum.xml"));
    Simulation simAlone(*alone);
    std::string reference = runHalves(simAlone, "alone", [] {});

    // Interleaved in one thread: A's first half, all of B, A's second half.
    auto a = Scene::loadFile(scenePath("double_pendulum.xml"));
    auto b = Scene::loadFile(scenePath("pendulum.xml"));
    Simulation simA(*a), simB(*b);
    std::string interleaved = runHalves(simA, "interleaved", [&] {
        RunOptions other;
        other.duration = 1.0;
        other.outputDirectory = freshDirectory("interleaved-b").string();
        simB.run(other);
    });
    EXPECT_GT(reference.size(), 1000u);
    EXPECT_TRUE(interleaved == reference);

    // Concurrently in two threads, each with its own scene: both equal a run made alone.
    auto single = Scene::loadFile(scenePath("double_pendulum.xml"));
    std::string whole = readFile(runScene(*single, "whole", 1.0) / "double_pendulum.csv");
    std::string fromThread[2];
    std::thread workers[2];
    for (int i = 0; i < 2; ++i)
        workers[i] = std::thread([i, &fromThread] {
            auto scene = Scene::loadFile(scenePath("double_pendulum.xml"));
            fromThread[i] = readFile(runScene(*scene, "thread-" + std::to_string(i), 1.0) / "double_pendulum.csv");
        });
    for (auto& w : workers) w.join();
    EXPECT_TRUE(fromThread[0] == whole);
    EXPECT_TRUE(fromThread[1] == whole);
}
