// The example controller plugin (examples/controller_plugin): the scene loads the plugin from the
// path it names, the PI controller drives the beam's tip to its goal, kp = mu with ki = 0 is the
// observer law of Eq. 23, the integral is frozen on saturated samples (anti-wind-up), and a scene
// without the RequiredPlugin does not know the component.
#include "../core/SceneTestUtil.h"

#include "../../examples/controller_plugin/PIEffectorController.h"

#include "solver/Simulation.h"

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace soro;
using namespace soro::test;

namespace {

const std::string kScene = std::string(SORO_SOURCE_DIR) + "/examples/controller_plugin/pi_beam.xml";
const std::string kLibrary = std::string(SORO_BINARY_DIR) + "/lib/libsoro_pi_controller.so";

std::string readText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The scene as shipped when this is the default build directory (its RequiredPlugin path,
// ../../build/lib, is then this build's library); otherwise the same path pointed at this build.
SceneOptions sceneOptions() {
    SceneOptions options;
    const auto named = std::filesystem::path(kScene).parent_path() / "../../build/lib/libsoro_pi_controller.so";
    if (!std::filesystem::exists(named) || !std::filesystem::equivalent(named, kLibrary))
        options.overrides = {{"soro_pi_controller.path", kLibrary}};
    return options;
}

struct PiRun {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> simulation;

    PiRun(long samples, std::vector<AttributeOverride> overrides = {}) {
        SceneOptions options = sceneOptions();
        options.overrides.insert(options.overrides.end(), overrides.begin(), overrides.end());
        scene = Scene::loadFile(kScene, options);
        simulation = std::make_unique<Simulation>(*scene);
        RunOptions run;
        run.samples = samples;
        run.outputDirectory = freshDirectory("pi-controller").string();
        simulation->run(run);
    }
    const ControllerTask& controller() const {
        return dynamic_cast<const ControllerTask&>(*simulation->findTask(*scene->findComponent("Beam/controller")));
    }
};

}  // namespace

TEST(ControllerPlugin, SceneLoadsThePluginFromThePathItNames) {
    auto scene = Scene::loadFile(kScene, sceneOptions());
    const ComponentInfo* info = scene->getRegistry().find("PIEffectorController");
    ASSERT_NE(info, nullptr);
    EXPECT_EQ(info->module, "soro_pi_controller");
    EXPECT_NE(dynamic_cast<const example::PIEffectorController*>(scene->findComponent("Beam/controller")), nullptr);
}

TEST(ControllerPlugin, DrivesTheTipToItsGoal) {
    // Ideal plant (measurement = the observer), kp = 0.5, ki = 10 1/s: from 1.43 mm the error
    // decreases (largest error of each block of 10 samples below the previous block's) to < 1e-9 mm.
    PiRun run(100);
    const auto& history = run.controller().getHistory();
    ASSERT_EQ(history.size(), 101u);
    EXPECT_NEAR(history.front().errorNorm, 1.43, 0.01);
    double previous = history.front().errorNorm * (1 + 1e-12);
    for (size_t block = 0; block < 10; ++block) {
        double largest = 0;
        for (size_t k = 10 * block + 1; k <= 10 * block + 10; ++k) largest = std::max(largest, history[k].errorNorm);
        EXPECT_LT(largest, previous) << "samples " << 10 * block + 1 << ".." << 10 * block + 10;
        previous = largest;
    }
    EXPECT_LT(history.back().errorNorm, 1e-9);
    EXPECT_EQ(run.controller().getStatistics().saturatedSamples, 0);
    for (const ActuatorCommand& c : history.back().commands) EXPECT_EQ(c.kind, ActuatorCommand::Kind::Displacement);
}

TEST(ControllerPlugin, ProportionalOnlyIsTheObserverLawOfEq23) {
    // kp = mu, ki = 0: the same error history as ObserverClosedLoopController mode="displacement".
    PiRun pi(20, {{"Beam/controller.ki", "0"}});
    std::string xml = readText(kScene);
    const std::string from = "<PIEffectorController name=\"controller\" kp=\"0.5\" ki=\"10\" goal=\"@goal\"/>";
    ASSERT_NE(xml.find(from), std::string::npos);
    xml.replace(xml.find(from), from.size(), "<ObserverClosedLoopController name=\"controller\" mu=\"0.5\" mode=\"displacement\" goal=\"@goal\"/>");
    const auto dir = freshDirectory("pi-controller-eq23");
    writeFile(dir / "pi_beam.xml", xml);
    SceneOptions options;
    options.overrides = {{"soro_pi_controller.path", kLibrary}};
    auto scene = Scene::loadFile((dir / "pi_beam.xml").string(), options);
    Simulation simulation(*scene);
    RunOptions run;
    run.samples = 20;
    run.outputDirectory = (dir / "out").string();
    simulation.run(run);
    const auto& observer = dynamic_cast<const ControllerTask&>(*simulation.findTask(*scene->findComponent("Beam/controller"))).getHistory();
    const auto& history = pi.controller().getHistory();
    ASSERT_EQ(observer.size(), history.size());
    for (size_t k = 0; k < history.size(); ++k) EXPECT_NEAR(history[k].errorNorm, observer[k].errorNorm, 1e-12) << k;
}

TEST(ControllerPlugin, IntegralIsFrozenWhileSaturated) {
    // The law alone on a model with W_ea = W_aa = I (so J = I), T = 0.01 s, kp = 0.5, ki = 10.
    example::PIEffectorController controller;
    controller.kp.parse("0.5");
    controller.ki.parse("10");
    example::PIEffectorLaw law(controller);
    ConstraintSpace space;
    space.Wea = Eigen::Matrix3d::Identity();
    space.Waa = Eigen::Matrix3d::Identity();
    space.deltaA = space.deltaE = space.lambda = Eigen::Vector3d::Zero();
    space.saturated.assign(3, false);
    std::vector<ActuatorLimits> limits(3, {0, 1e9, -1e9, 1e9, 1e9});
    limits[0].maxDisplacement = 0.1;  // cable 0 shortens by 0.1 mm at most
    Eigen::VectorXd goal = Eigen::Vector3d(1, 0.01, 0);
    std::vector<ActuatorCommand> commands(3);
    auto sample = [&](long k) {
        const EffectorMeasurement measured{0.01 * k, space.deltaE};
        law.calcCommands({k, 0.01 * k, 0.01, measured, goal, space, limits}, commands);
    };
    // e = (1, 0.01, 0): the target 0.5 + 0.1 = 0.6 mm exceeds 0.1 mm: saturated, I stays 0.
    sample(0);
    EXPECT_NEAR(commands[0].value, 0.5 * 1 + 10 * 0.01 * 1, 1e-12);
    EXPECT_EQ(law.getIntegral().norm(), 0.0);
    // The goal within reach: I takes T e.
    goal = Eigen::Vector3d(0.05, 0.01, 0);
    sample(1);
    EXPECT_NEAR(law.getIntegral()[0], 0.01 * 0.05, 1e-15);
    EXPECT_NEAR(law.getIntegral()[1], 0.01 * 0.01, 1e-15);
    // An actuator held at a limit by the solver also freezes it.
    space.saturated[2] = true;
    sample(2);
    EXPECT_NEAR(law.getIntegral()[0], 0.01 * 0.05, 1e-15);
}

TEST(ControllerPlugin, WithoutRequiredPluginTheComponentIsUnknown) {
    std::string xml = readText(kScene);
    const std::string plugin = "<RequiredPlugin name=\"soro_pi_controller\" path=\"../../build/lib/libsoro_pi_controller.so\"/>";
    ASSERT_NE(xml.find(plugin), std::string::npos);
    xml.replace(xml.find(plugin), plugin.size(), "");
    try {
        Scene::loadText(xml, "pi_beam.xml");
        ADD_FAILURE() << "expected an unknown-component error";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown component 'PIEffectorController'"), std::string::npos) << e.what();
        const Diagnostic& d = e.diagnostics().front();
        int line = 1;
        for (size_t i = 0; i < xml.find("<PIEffectorController"); ++i) line += xml[i] == '\n';
        EXPECT_EQ(d.location.line, line);
    }
}
