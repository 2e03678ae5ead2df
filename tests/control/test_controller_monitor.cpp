// ControllerMonitor: one CSV row per sample of a controller (docs/outputs.md). The rows read back
// exactly what the ControllerTask recorded (measured and desired rows, error norm, saturation) and
// what the ConstraintSolver held (lambda, delta_a); saturated samples are flagged and their count
// is the controller's statistics. On the control beam of ControlBeam.h.
#include "ControlBeam.h"

#include "../multibody/CsvTable.h"

using namespace soro;
using namespace soro::test;

namespace {

struct MonitoredRun {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> simulation;
    CsvTable csv;

    MonitoredRun(const std::string& xml, long samples) {
        scene = Scene::loadText(xml, "monitor.xml");
        simulation = std::make_unique<Simulation>(*scene);
        RunOptions options;
        options.samples = samples;
        options.outputDirectory = freshDirectory("controller-monitor").string();
        simulation->run(options);
        csv = readCsv(options.outputDirectory + "/control.csv");
    }
    const ControllerTask& controller() const {
        return dynamic_cast<const ControllerTask&>(*simulation->findTask(*scene->findComponent("Beam/controller")));
    }
    const ConstraintSpace& space() const {
        return dynamic_cast<const ConstraintSolverTask&>(*simulation->findTask(*scene->findComponent("Beam/constraints"))).getConstraintSpace();
    }
};

const std::string kMonitor = R"(<ControllerMonitor name="monitor" filename="control.csv"/>)";

}  // namespace

TEST(ControllerMonitor, OneRowPerSampleWithTheControllersRecord) {
    // Four two-sided cables, force mode, mu = 0.5, the goal 0.1 mm from the rest tip.
    MonitoredRun run(controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5"/>)" + kMonitor,
                                 R"(minForce="-1e9")", "100 5.06 5.08"),
                     10);
    const std::vector<std::string> header = {
        "sample",       "time",         "tip.x.measured", "tip.x.desired", "tip.y.measured", "tip.y.desired", "tip.z.measured",
        "tip.z.desired", "error_norm",  "north.lambda",   "north.delta_a", "east.lambda",    "east.delta_a",  "south.lambda",
        "south.delta_a", "west.lambda", "west.delta_a",   "saturated"};
    EXPECT_EQ(run.csv.header, header);
    const auto& history = run.controller().getHistory();
    ASSERT_EQ(run.csv.rows.size(), history.size());
    ASSERT_EQ(history.size(), 11u);
    const char* axes[3] = {"x", "y", "z"};
    for (size_t k = 0; k < history.size(); ++k) {
        EXPECT_EQ(run.csv.values("sample")[k], static_cast<double>(k));
        EXPECT_EQ(run.csv.values("time")[k], history[k].time);
        for (int j = 0; j < 3; ++j) {
            EXPECT_EQ(run.csv.values(std::string("tip.") + axes[j] + ".measured")[k], history[k].measured[j]);
            EXPECT_EQ(run.csv.values(std::string("tip.") + axes[j] + ".desired")[k], history[k].goal[j]);
        }
        EXPECT_EQ(run.csv.values("error_norm")[k], history[k].errorNorm);
        EXPECT_EQ(run.csv.values("saturated")[k], 0.0);
    }
    // The error decreases (|1 - mu| per sample) and the last row holds the solver's last lambda, delta_a.
    EXPECT_LT(run.csv.values("error_norm").back(), 1e-3 * run.csv.values("error_norm").front());
    const ConstraintSpace& space = run.space();
    const char* cables[4] = {"north", "east", "south", "west"};
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(run.csv.values(std::string(cables[i]) + ".lambda").back(), space.lambda[i]);
        EXPECT_EQ(run.csv.values(std::string(cables[i]) + ".delta_a").back(), space.deltaA[i]);
    }
    EXPECT_EQ(run.csv.values("north.lambda").front(), 0.0);
}

TEST(ControllerMonitor, SaturatedSamplesAreFlaggedAndCounted) {
    // Three one-sided cables limited to 10 mN and a goal 25 mm above the tip: unreachable, so the
    // commands are clamped at every sample but the first (at rest, lambda = 0 is not held at a limit).
    MonitoredRun run(controlBeam(threeCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5"/>)" + kMonitor,
                                 R"(maxForce="10")", "100 5 30"),
                     8);
    const std::vector<double> saturated = run.csv.values("saturated");
    const auto& history = run.controller().getHistory();
    ASSERT_EQ(saturated.size(), history.size());
    double count = 0;
    for (size_t k = 0; k < saturated.size(); ++k) {
        EXPECT_EQ(saturated[k], history[k].saturated ? 1.0 : 0.0) << k;
        count += saturated[k];
    }
    EXPECT_GE(count, 7.0);
    EXPECT_EQ(count, static_cast<double>(run.controller().getStatistics().saturatedSamples));
    // Tensions never beyond the limit.
    for (const char* c : {"a", "b", "c"})
        for (double lambda : run.csv.values(std::string(c) + ".lambda")) EXPECT_LE(lambda, 10.0 + 1e-9);
}

TEST(ControllerMonitor, RowNamesForSelectedDirectionsAndSeveralPoints) {
    // Effector rows named <effector>.<point>.<axis>, only the used directions.
    std::string xml = controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5"/>)" + kMonitor,
                                  R"(minForce="-1e9")", "100 5 5  100 5 5");
    const std::string from = R"(<MechanicalObject name="points" position="100 5 5"/>)";
    ASSERT_NE(xml.find(from), std::string::npos);
    xml.replace(xml.find(from), from.size(), R"(<MechanicalObject name="points" position="100 5 5  90 5 5"/>)");
    const std::string effector = R"(<PositionEffector name="tip" )";
    xml.replace(xml.find(effector), effector.size(), R"(<PositionEffector name="tip" useDirections="0 1 1" )");
    MonitoredRun run(xml, 2);
    const std::vector<std::string> expected = {"sample", "time", "tip.0.y.measured", "tip.0.y.desired", "tip.0.z.measured", "tip.0.z.desired",
                                               "tip.1.y.measured", "tip.1.y.desired", "tip.1.z.measured", "tip.1.z.desired", "error_norm"};
    ASSERT_GE(run.csv.header.size(), expected.size());
    EXPECT_EQ(std::vector<std::string>(run.csv.header.begin(), run.csv.header.begin() + expected.size()), expected);
}

TEST(ControllerMonitor, NeedsOneController) {
    auto expectError = [](const std::string& controllers, const std::string& fragment) {
        try {
            Scene::loadText(controlBeam(fourCables(), controllers + kMonitor, R"(minForce="-1e9")"), "monitor.xml");
            ADD_FAILURE() << "expected: " << fragment;
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    expectError("", "ControllerMonitor 'monitor': attribute 'controller': found no controller in /Beam");
    expectError(R"(<ObserverClosedLoopController name="controller"/><OpenLoopController name="open"/>)",
                "ControllerMonitor 'monitor': attribute 'controller': found 2 controllers in /Beam");
}
