// The simulated robot behind the hardware-style interface (control/RobotInterface.h): the control
// beam of ControlBeam.h is the observer; a second beam in its own node is the plant (a
// ServoCablePlant on its ConstraintSolver, its cables following the controller's displacement
// targets) measured by a MotionCaptureSensor. Checks: a plant equal to the observer behaves as the
// ideal plant; a stiffer, finer, dynamic plant with 0.1 mm noise is still controlled to within
// 3 sigma, and much better than in open loop; the noise is deterministic for a seed and has the
// standard deviation asked for; bad scenes.
#include "ControlBeam.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace soro;
using namespace soro::test;

namespace {

const std::string kTwoSided = R"(minForce="-1e9")";

// The plant node (its effector's effectorGoal is unused: the controller's goal is the observer's). `body`: mesh, FEM, mass and solver lines; cables as the observer's (same
// pull, via and anchor points), servo rate limit `maxDispVariation` (mm per sample).
struct PlantOptions {
    std::string mesh;            // MeshLoader / GridMesh element named "mesh"
    double youngModulus = 150;   // kPa
    double poissonRatio = 0.45;
    std::string solver = R"(<StaticSolver/>)";
    std::string constraintSolver = R"(<ConstraintSolver name="constraints" tolerance="1e-12"/>)";
    std::string sensor = R"(<MotionCaptureSensor name="mocap" sigma="0"/>)";
    std::string cableAttributes = kTwoSided;
    double totalMass = 0.01;     // kg
};

std::string sameMesh() { return R"(<MeshLoader name="mesh" filename=")" + controlBeamMesh() + R"("/>)"; }
// The same geometry, 1.5x finer on each axis (15 x 3 x 3 cells instead of 10 x 2 x 2).
std::string finerMesh() { return R"(<GridMesh name="mesh" min="0 0 0" max="100 10 10" n="15 3 3"/>)"; }
// Backward Euler with Rayleigh damping, sub-stepped.
std::string dynamics(double rayleighMass, double rayleighStiffness, int substeps) {
    return R"(<EulerImplicitSolver rayleighMass=")" + formatValue(rayleighMass) + R"(" rayleighStiffness=")" + formatValue(rayleighStiffness) +
           R"(" substeps=")" + std::to_string(substeps) + R"("/>)";
}

// The observer's body (mesh and constants), dynamic: backward Euler with Rayleigh damping 0.05 s
// on K, 4 substeps per sample, 1 g.
PlantOptions dynamicSameBody() {
    PlantOptions same;
    same.mesh = sameMesh();
    same.solver = dynamics(0, 0.05, 4);
    same.totalMass = 0.001;
    same.constraintSolver = R"(<ConstraintSolver name="constraints"/>)";
    return same;
}

std::string plantNode(const std::vector<ControlCable>& cables, const PlantOptions& o) {
    std::string xml = R"(    <Node name="Plant">
        )" + o.mesh + R"(
        <MeshTopology name="topology" src="@mesh"/>
        <MechanicalObject name="dofs" src="@mesh"/>
        <TetrahedronFEMForceField method="small" youngModulus=")" + formatValue(o.youngModulus) + R"(" poissonRatio=")" +
                      formatValue(o.poissonRatio) + R"("/>
        <UniformMass totalMass=")" + formatValue(o.totalMass) + R"("/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        )" + o.solver + R"(
        )" + o.constraintSolver + R"(
        <ServoCablePlant name="servos"/>
        )" + o.sensor + "\n";
    for (const ControlCable& c : cables) {
        const std::string y = formatValue(c.y), z = formatValue(c.z);
        xml += R"(        <Node name=")" + c.name + R"(">
            <MechanicalObject name="points" position="50 )" + y + " " + z + " 99 " + y + " " + z + R"("/>
            <CableActuator name=")" + c.name + R"(" pullPoint="-10 )" + y + " " + z + R"(" )" + o.cableAttributes + R"(/>
            <BarycentricMapping/>
        </Node>
)";
    }
    return xml + R"(        <Node name="Tip">
            <MechanicalObject name="points" position="100 5 5"/>
            <PositionEffector name="tip" effectorGoal="100 5 5"/>
            <BarycentricMapping/>
        </Node>
    </Node>
)";
}

// The observer beam (ControlBeam.h) with `controller`, and the plant beside it.
std::string robotScene(const std::string& controller, const PlantOptions& plant, const std::string& goal, double dt = 0.01,
                       const std::string& gravity = "0 0 0", const std::vector<ControlCable>& cables = fourCables()) {
    std::string xml = controlBeam(cables, controller, kTwoSided, goal);
    xml.replace(xml.find(R"(gravity="0 0 0")"), 15, "gravity=\"" + gravity + "\"");
    xml.replace(xml.find(R"(totalMass="0.01")"), 16, "totalMass=\"" + formatValue(plant.totalMass) + "\"");
    xml.replace(xml.find(R"(dt="0.01")"), 9, "dt=\"" + formatValue(dt) + "\"");
    xml.erase(xml.rfind("</Node>"));
    return xml + plantNode(cables, plant) + "</Node>";
}

std::string controllerXml(const std::string& type, double mu, const std::string& mode, bool robot) {
    return "<" + type + R"( name="controller" mu=")" + formatValue(mu) + R"(" mode=")" + mode + "\"" +
           (robot ? R"( plant="@/Plant/servos" sensor="@/Plant/mocap")" : "") + "/>";
}

// A goal at distance d (mm) from the rest tip, in the direction (0, 0.6, 0.8).
std::string goalAt(double d) { return "100 " + formatValue(5 + 0.6 * d) + " " + formatValue(5 + 0.8 * d); }
Eigen::Vector3d goalVector(double d) { return {100, 5 + 0.6 * d, 5 + 0.8 * d}; }

// A run that records the plant's true effector rows at every sample (what the sensor measured
// before its noise).
struct RobotRun {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> simulation;
    std::vector<Eigen::VectorXd> truth;  // plant delta_e per sample (0, 1, ...), as the controller's history

    RobotRun(const std::string& xml, long samples) {
        scene = Scene::loadText(xml, "robot.xml");
        simulation = std::make_unique<Simulation>(*scene);
        run(samples);
    }
    void run(long samples) {
        truth.clear();
        RunOptions options;
        options.samples = samples;
        options.outputDirectory = freshDirectory("plant").string();
        const Component* plant = scene->findComponent("Plant/constraints");
        options.progress = [this, plant](const SampleInfo&, long) {
            if (plant) truth.push_back(dynamic_cast<ConstraintSolverTask*>(simulation->findTask(*plant))->getConstraintSpace().deltaE);
        };
        simulation->run(options);
    }
    const ControllerTask& controller() const {
        return *dynamic_cast<ControllerTask*>(simulation->findTask(*scene->findComponent("Beam/controller")));
    }
    // |plant effector - goal| per sample, mm.
    std::vector<double> trueErrors(const Eigen::Vector3d& goal) const {
        std::vector<double> out;
        for (const Eigen::VectorXd& y : truth) out.push_back((y - goal).norm());
        return out;
    }
};

double mean(const std::vector<double>& v, size_t from = 0) {
    double sum = 0;
    for (size_t i = from; i < v.size(); ++i) sum += v[i];
    return sum / static_cast<double>(v.size() - from);
}

}  // namespace

// ---- Plant = observer: the closed loop behaves as on the ideal plant ----

TEST(SimulatedRobot, PlantEqualToObserverBehavesAsTheIdealPlant) {
    // Same mesh and constants, quasi-static, no noise. Force mode: the plant's servos get
    // delta_a,k + W_aa dlambda (Eq. 8), which the observer reaches up to the cable-geometry
    // nonlinearity (second order in the step): the histories agree closely. Displacement mode:
    // both get the same targets.
    PlantOptions same;
    same.mesh = sameMesh();
    const double d = 1e-3;
    for (const std::string mode : {"force", "displacement"}) {
        RobotRun ideal(robotScene(controllerXml("ObserverClosedLoopController", 0.5, mode, false), same, goalAt(d)), 20);
        RobotRun robot(robotScene(controllerXml("ObserverClosedLoopController", 0.5, mode, true), same, goalAt(d)), 20);
        const auto& a = ideal.controller().getHistory();
        const auto& b = robot.controller().getHistory();
        ASSERT_EQ(a.size(), b.size());
        double worst = 0;
        for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k].errorNorm - b[k].errorNorm) / d);
        EXPECT_LT(worst, 1e-4) << mode;
        EXPECT_LT(b.back().errorNorm, 1e-8) << mode;
        // The servos got displacement targets, one per cable.
        ASSERT_EQ(b.back().plantCommands.size(), 4u);
        for (const ActuatorCommand& c : b.back().plantCommands) EXPECT_EQ(c.kind, ActuatorCommand::Kind::Displacement);
        std::printf("%s mode: plant = observer: largest |e| difference to the ideal plant %.2e of the start, final error %.2e mm\n", mode.c_str(),
                    worst, b.back().errorNorm);
    }
}

TEST(SimulatedRobot, DynamicPlantEqualToObserverConverges) {
    // The same body, but dynamic (backward Euler, Rayleigh damping 0.05 s on K, 4 substeps per
    // 30 ms sample, 1 g): the loop still converges to the goal. (Measured: 1 mm -> 1e-13 mm in 60
    // samples, about 0.5 per sample as on the ideal plant.)
    const PlantOptions same = dynamicSameBody();
    const double d = 1.0;
    RobotRun robot(robotScene(controllerXml("ObserverClosedLoopController", 0.5, "force", true), same, goalAt(d), 0.03), 60);
    const std::vector<double> e = robot.trueErrors(goalVector(d));
    EXPECT_LT(e.back(), 1e-4);
    EXPECT_LT(robot.controller().getHistory().back().errorNorm, 1e-4);
    std::printf("dynamic plant = observer: error %.3g mm -> %.3g mm after %zu samples (largest %.3g)\n", e.front(), e.back(), e.size(),
                *std::max_element(e.begin(), e.end()));
}

TEST(SimulatedRobot, SubsteppedServosFollowTheirTargets) {
    // Open loop on a dynamic plant = observer with 4 substeps per sample: the servos' targets are
    // met and the plant settles where the observer is. (With the tensions held over the substeps
    // and the correction in the last one only, this beam diverged within 10 samples.)
    const PlantOptions same = dynamicSameBody();
    RobotRun robot(robotScene(controllerXml("OpenLoopController", 0.5, "force", true), same, goalAt(1.0), 0.03), 30);
    const auto* plant = dynamic_cast<ConstraintSolverTask*>(robot.simulation->findTask(*robot.scene->findComponent("Plant/constraints")));
    const auto* observer = dynamic_cast<ConstraintSolverTask*>(robot.simulation->findTask(*robot.scene->findComponent("Beam/constraints")));
    const ControlSample& last = robot.controller().getHistory().back();
    double largest = 0;
    for (const Eigen::VectorXd& y : robot.truth) largest = std::max(largest, (y - goalVector(1.0)).norm());
    EXPECT_LT(largest, 1.5);  // bounded: it started 1 mm away
    EXPECT_LT((plant->getConstraintSpace().deltaA - observer->getConstraintSpace().deltaA).norm(), 1e-6);
    EXPECT_LT((plant->getConstraintSpace().deltaE - observer->getConstraintSpace().deltaE).norm(), 1e-6);
    EXPECT_LT(last.errorNorm, 1e-6);
}

// ---- A stiffer, finer, dynamic plant measured with noise ----

namespace {

// The mismatched robot: a finer mesh (15 x 3 x 3 cells), E 15% higher, nu 0.42 instead of 0.45,
// dynamic (1 g, Rayleigh 0.05 s, 4 substeps per 30 ms sample), servos limited to 0.5 mm per
// sample, motion capture with sigma = 0.1 mm.
PlantOptions stifferNoisyPlant(int seed = 7, double sigma = 0.1) {
    PlantOptions o;
    o.mesh = finerMesh();
    o.youngModulus = 150 * 1.15;
    o.poissonRatio = 0.42;
    o.solver = dynamics(0, 0.05, 4);
    o.totalMass = 0.001;
    o.constraintSolver = R"(<ConstraintSolver name="constraints"/>)";
    o.sensor = R"(<MotionCaptureSensor name="mocap" sigma=")" + formatValue(sigma) + R"(" seed=")" + std::to_string(seed) + R"("/>)";
    o.cableAttributes = std::string(kTwoSided) + R"( maxDispVariation="0.5")";
    return o;
}

}  // namespace

TEST(SimulatedRobot, StifferNoisyPlantClosedLoopBeatsOpenLoop) {
    // A goal 10 mm away, 150 samples of 30 ms (4.5 s), mu = 0.5 (force mode; the servos get
    // delta_a + W_aa dlambda). The servo-driven cables impose the shortenings, so the E mismatch
    // alone hardly matters (J = W_ea W_aa^+ does not change when E scales); the open loop's
    // error comes from the mesh and Poisson ratio mismatch (0.73 mm here).
    const double d = 10.0, sigma = 0.1;
    const long samples = 150;
    RobotRun closed(robotScene(controllerXml("ObserverClosedLoopController", 0.5, "force", true), stifferNoisyPlant(), goalAt(d), 0.03), samples);
    RobotRun open(robotScene(controllerXml("OpenLoopController", 0.5, "force", true), stifferNoisyPlant(), goalAt(d), 0.03), samples);
    const std::vector<double> ec = closed.trueErrors(goalVector(d)), eo = open.trueErrors(goalVector(d));
    // The true error (plant effector - goal) over the run and over its last second.
    const double averageClosed = mean(ec), averageOpen = mean(eo);
    const double lastClosed = mean(ec, ec.size() - 33), lastOpen = mean(eo, eo.size() - 33);
    std::printf("stiffer noisy plant: average error closed %.3f mm, open %.3f mm (ratio %.1f); last second closed %.3f mm, open %.3f mm; "
                "final closed %.3f mm, open %.3f mm; measured average closed %.3f mm\n",
                averageClosed, averageOpen, averageOpen / averageClosed, lastClosed, lastOpen, ec.back(), eo.back(),
                closed.controller().getStatistics().sumError / closed.controller().getStatistics().samples);
    EXPECT_LT(lastClosed, 3 * sigma);
    EXPECT_LT(*std::max_element(ec.end() - 33, ec.end()), 3 * sigma);
    EXPECT_GT(averageOpen, 3 * averageClosed);
    EXPECT_GT(lastOpen, 4 * lastClosed);
}

// ---- The sensor's noise ----

TEST(SimulatedRobot, NoiseIsDeterministicForASeedWithTheRightSigma) {
    // The plant at rest (open loop, goal at the rest tip, quasi-static plant = observer): the
    // measurement minus the plant's true rows is the noise alone.
    auto scene = [](int seed, double sigma) {
        PlantOptions o;
        o.mesh = sameMesh();
        o.sensor = R"(<MotionCaptureSensor name="mocap" sigma=")" + formatValue(sigma) + R"(" seed=")" + std::to_string(seed) + R"("/>)";
        return robotScene(controllerXml("OpenLoopController", 0.5, "force", true), o, "100 5 5");
    };
    const long samples = 400;
    RobotRun a(scene(7, 0.1), samples);
    const auto& h = a.controller().getHistory();  // samples 0..400, as the truth
    ASSERT_EQ(h.size(), a.truth.size());
    std::vector<double> noise;
    for (size_t k = 0; k < h.size(); ++k)
        for (Eigen::Index r = 0; r < 3; ++r) noise.push_back(h[k].measured[r] - a.truth[k][r]);
    double sum = 0, squares = 0;
    for (double n : noise) sum += n, squares += n * n;
    const double average = sum / noise.size(), deviation = std::sqrt(squares / noise.size() - average * average);
    std::printf("noise over %zu draws: mean %.4f mm, standard deviation %.4f mm (sigma 0.1)\n", noise.size(), average, deviation);
    // 1203 draws: the standard deviation is within 3 x 2% of sigma, the mean within 3 x 0.003 mm.
    EXPECT_NEAR(deviation, 0.1, 0.006);
    EXPECT_NEAR(average, 0.0, 0.009);
    // The same seed gives the same measurements, after a reset too; another seed does not.
    RobotRun b(scene(7, 0.1), samples), c(scene(8, 0.1), samples);
    for (size_t k = 0; k < h.size(); ++k) EXPECT_EQ(h[k].measured, b.controller().getHistory()[k].measured) << k;
    EXPECT_NE(h[5].measured, c.controller().getHistory()[5].measured);
    const Eigen::VectorXd first = h[5].measured;
    a.simulation->reset();
    a.run(samples);
    EXPECT_EQ(a.controller().getHistory()[5].measured, first);
}

// ---- Bad scenes ----

TEST(SimulatedRobot, BadInput) {
    PlantOptions o;
    o.mesh = sameMesh();
    const std::string good = controllerXml("ObserverClosedLoopController", 0.5, "force", true);
    auto expect = [](const std::string& xml, const std::string& token, const std::string& fragment) {
        expectSceneErrorAt(xml, token, fragment);
    };
    // sigma < 0.
    {
        PlantOptions bad = o;
        bad.sensor = R"(<MotionCaptureSensor name="mocap" sigma="-0.1"/>)";
        expect(robotScene(good, bad, "100 5 5"), "sigma=", "MotionCaptureSensor 'mocap': attribute 'sigma'");
    }
    // A sensor link to something that is not a sensor, a plant link to something that is not a driver.
    expect(robotScene(R"(<ObserverClosedLoopController name="controller" sensor="@/Plant/servos"/>)", o, "100 5 5"), "sensor=",
           "attribute 'sensor'");
    expect(robotScene(R"(<ObserverClosedLoopController name="controller" sensor="@/Plant/servos"/>)", o, "100 5 5"), "sensor=",
           "EffectorSensor");
    expect(robotScene(R"(<ObserverClosedLoopController name="controller" plant="@/Plant/mocap"/>)", o, "100 5 5"), "plant=",
           "ActuatorDriver");
    // A plant with three cables for an observer with four.
    {
        std::string xml = robotScene(good, o, "100 5 5");
        const size_t plant = xml.find(R"(<Node name="Plant">)");
        const size_t west = xml.find(R"(<Node name="west">)", plant);
        xml.erase(west, xml.find("</Node>", west) + 7 - west);
        expect(xml, "plant=", "ServoCablePlant 'servos' drives 3 cables, but ConstraintSolver 'constraints' (the observer) has 4 actuators");
    }
}

// ---- A goal relative to the start, its origin averaged over a window ----

TEST(SimulatedRobot, StartWindowAveragesTheMeasurementsBeforeControl) {
    // The dynamic plant falls under gravity from t = 0 and still moves when control starts
    // (t = 0.1 s, sample 10); with startWindow 0.05 s the origin is the mean of the measurements
    // (sigma 0: the plant's true rows) at samples 5 ... 10, recorded by the run itself.
    const std::string controller = R"(<EffectorGoal name="goal" origin="start" startWindow="0.05" position="0 0.5 -0.2"/>)"
                                   R"(<ObserverClosedLoopController name="controller" mu="0.5" startTime="0.1" goal="@goal" )"
                                   R"(plant="@/Plant/servos" sensor="@/Plant/mocap"/>)";
    RobotRun run(robotScene(controller, dynamicSameBody(), "100 5 5", 0.01, "0 0 -9810"), 12);
    ASSERT_GE(run.truth.size(), 11u);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(3);
    for (size_t k = 5; k <= 10; ++k) mean += run.truth[k] / 6.0;
    EXPECT_GT((run.truth[10] - run.truth[5]).norm(), 1e-2);  // the plant moves within the window
    const ControlSample& first = run.controller().getHistory().front();
    EXPECT_EQ(first.sample, 10);
    EXPECT_LT((first.goal - (mean + Eigen::Vector3d(0, 0.5, -0.2))).norm(), 1e-12) << first.goal.transpose() << " vs " << mean.transpose();
    // The same origin at the next samples.
    EXPECT_LT((run.controller().getLast().goal - first.goal).norm(), 1e-15);

    // A window longer than the time before control starts is an error at the goal link.
    std::string tooLong = robotScene(controller, dynamicSameBody(), "100 5 5", 0.01, "0 0 -9810");
    tooLong.replace(tooLong.find(R"(startWindow="0.05")"), 18, R"(startWindow="0.2")");
    expectSceneErrorAt(tooLong, "goal=", "averages its origin over startWindow 0.2 s, longer than the time before control starts (startTime 0.1 s)");
}

// ---- Servo calibration: a plant tensioned by force before control starts ----

TEST(SimulatedRobot, ServosFollowTheModelsIncrementsFromTheirOwnZero) {
    // Plant E = 200 kPa, observer 150 kPa, both held at 5 mN per cable until startTime: under the
    // same tensions their cables shorten by different amounts. At the first command the servos
    // take offset = plant delta_a - observer delta_a and then meet every target plus that offset
    // (quasi-static plant: to the solver's tolerance); with calibrate="false" they meet the
    // targets as they are.
    std::vector<ControlCable> cables = fourCables();
    for (ControlCable& c : cables) c.attributes = R"(initialForce="5")";
    for (const bool calibrate : {true, false}) {
        PlantOptions plant;
        plant.mesh = sameMesh();
        plant.youngModulus = 200;
        plant.cableAttributes = kTwoSided + R"( initialForce="5")";
        std::string xml = robotScene(R"(<OpenLoopController name="controller" mu="0.5" startTime="0.02" plant="@/Plant/servos"/>)", plant,
                                     goalAt(0.5), 0.01, "0 0 0", cables);
        if (!calibrate) xml.replace(xml.find(R"(<ServoCablePlant name="servos"/>)"), 32, R"(<ServoCablePlant name="servos" calibrate="false"/>)");
        std::unique_ptr<Scene> scene = Scene::loadText(xml, "robot.xml");
        Simulation simulation(*scene);
        std::vector<Eigen::VectorXd> plantDelta, observerDelta;
        RunOptions options;
        options.samples = 6;
        options.outputDirectory = freshDirectory("calibration").string();
        options.progress = [&](const SampleInfo&, long) {
            plantDelta.push_back(dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*scene->findComponent("Plant/constraints")))
                                     ->getConstraintSpace()
                                     .deltaA);
            observerDelta.push_back(dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*scene->findComponent("Beam/constraints")))
                                        ->getConstraintSpace()
                                        .deltaA);
        };
        simulation.run(options);
        const auto& h = dynamic_cast<ControllerTask*>(simulation.findTask(*scene->findComponent("Beam/controller")))->getHistory();
        ASSERT_EQ(h.front().sample, 2);
        const Eigen::VectorXd offset = plantDelta[2] - observerDelta[2];
        EXPECT_GT(offset.cwiseAbs().minCoeff(), 1e-3) << "the stiffer plant's cables shorten less under 5 mN";
        for (size_t j = 0; j + 1 < h.size(); ++j)
            for (int i = 0; i < 4; ++i) {
                const double target = h[j].plantCommands[i].value + (calibrate ? offset[i] : 0.0);
                EXPECT_NEAR(plantDelta[static_cast<size_t>(h[j].sample) + 1][i], target, 1e-7) << "sample " << h[j].sample << " cable " << i;
            }
    }
}
