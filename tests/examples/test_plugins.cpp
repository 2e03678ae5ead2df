// Plugins: the example plugin loads and its component works (against the analytic decay of a
// damped pendulum); broken plugins are clear errors, not crashes.
#include "../core/SceneTestUtil.h"
#include "../multibody/CsvTable.h"

#include "solver/Simulation.h"

#include <cmath>

using namespace soro;
using namespace soro::test;

namespace {

const std::string kLibDir = std::string(SORO_BINARY_DIR) + "/lib";
const std::string kExampleScene = std::string(SORO_SOURCE_DIR) + "/examples/plugin/damped_pendulum.xml";

SceneOptions withPluginPath() {
    SceneOptions options;
    options.pluginDirectories = {kLibDir};
    return options;
}

void expectPluginError(const std::string& library, const std::string& fragment) {
    std::string element = "    <RequiredPlugin name=\"bad\" path=\"" + kLibDir + "/" + library + "\"/>";
    auto dir = freshDirectory("bad-plugin-" + library);
    writeFile(dir / "scene.xml", sceneXml(element + "\n"));
    try {
        Scene::loadFile((dir / "scene.xml").string());
        ADD_FAILURE() << "expected: " << fragment;
    } catch (const SceneError& e) {
        const Diagnostic& d = e.diagnostics().front();
        EXPECT_EQ(d.location.line, 2);
        EXPECT_EQ(d.location.column, static_cast<int>(element.find("path")) + 1);
        EXPECT_NE(d.message.find(fragment), std::string::npos) << e.what();
    }
}

}  // namespace

TEST(Plugins, ExamplePluginAddsItsComponent) {
    auto scene = Scene::loadFile(kExampleScene, withPluginPath());
    const ComponentInfo* info = scene->getRegistry().find("ExampleLinearDamping");
    ASSERT_NE(info, nullptr);
    EXPECT_EQ(info->module, "soro_example_plugin");
    EXPECT_NE(scene->findComponent("Pendulum/air"), nullptr);
}

TEST(Plugins, ExampleDampingGivesTheAnalyticDecay) {
    // Point mass on a rod with F = -c v: theta'' + (c/m) theta' + (g/L) theta = 0, so the swing
    // amplitude decays as exp(-c t / 2m) (small angle).
    SceneOptions options = withPluginPath();
    options.overrides = {{"Pendulum/hinge.angle", "1"}, {"root.dt", "0.002"}};
    auto scene = Scene::loadFile(kExampleScene, options);
    Simulation simulation(*scene);
    RunOptions run;
    run.duration = 6.0;
    run.outputDirectory = freshDirectory("damped").string();
    simulation.run(run);
    auto csv = readCsv(run.outputDirectory + "/damped_pendulum.csv");
    auto t = csv.values("time"), x = csv.values("bob.x");
    // Successive maxima of -x (the swing starts towards -x).
    std::vector<std::pair<double, double>> peaks;
    for (size_t i = 1; i + 1 < x.size(); ++i)
        if (-x[i] > -x[i - 1] && -x[i] >= -x[i + 1]) peaks.emplace_back(t[i], -x[i]);
    ASSERT_GE(peaks.size(), 3u);
    double measured = std::log(peaks.front().second / peaks.back().second) / (peaks.back().first - peaks.front().first);
    double expected = 0.2 / (2 * 1.0);
    EXPECT_NEAR(measured, expected, 0.01 * expected);
}

TEST(Plugins, LoadsOnlyFromNamedPaths) {
    // Without --plugin-path and without a path, the plugin is not searched for anywhere else.
    EXPECT_THROW(Scene::loadFile(kExampleScene), SceneError);
}

TEST(Plugins, VersionMismatchIsAnError) {
    expectPluginError("libsoro_bad_plugin_1.so", "was built against soro-0.0, but this is " SORO_PLUGIN_ABI);
}

TEST(Plugins, MissingRegistrationFunctionIsAnError) {
    expectPluginError("libsoro_bad_plugin_2.so", "has no registration function");
}

TEST(Plugins, ThrowingRegistrationIsAnError) {
    expectPluginError("libsoro_bad_plugin_3.so", "registration failed: database of widgets unavailable");
}

TEST(Plugins, LibraryThatIsNotAPluginIsAnError) {
    expectPluginError("libsoro.so", "is not a soro plugin (no soro_plugin_abi entry point");
}

TEST(Plugins, MissingLibraryIsAnError) { expectPluginError("libnothing.so", "plugin library not found"); }
