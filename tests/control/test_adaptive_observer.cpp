// The adaptive observer (control/AdaptiveObserver.h): its sensitivities d delta_e / d theta from
// the FEM model against central finite differences of the model itself, and the estimator in the
// loop on the control beam (observer and plant of ControlBeam.h).
#include "ControlBeam.h"

#include "softbody/SoftBodyParts.h"

#include <gtest/gtest.h>

using namespace soro;
using namespace soro::test;

namespace {

const std::string kTwoSided = R"(minForce="-1e9")";

// The control beam with gravity (a load the model knows, so that its stiffness shows at held
// cable lengths), corotational (a nonlinear model), Newton to round-off, the tangent refactored at
// every iteration (the factor held after the sample is that of its equilibrium).
std::string sensitivityBeam() {
    std::string xml = controlBeam(threeCables(), "", kTwoSided);
    auto replace = [&](const std::string& from, const std::string& to) {
        const size_t at = xml.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        xml.replace(at, from.size(), to);
    };
    replace(R"(gravity="0 0 0")", R"(gravity="0 -9810 -4000")");
    replace(R"(<TetrahedronFEMForceField method="small")", R"(<TetrahedronFEMForceField name="fem" method="large" formulation="energy")");
    replace(R"(<UniformMass totalMass="0.01"/>)", R"(<UniformMass totalMass="0.05"/>)");
    return xml;
}

// What one run of the beam gives at its last sample: delta_e and, optionally, the sensitivity.
struct SensitivityRun {
    Eigen::VectorXd deltaE;
    Eigen::MatrixXd Phi;
};

// Two samples with cable a and b held at displacement targets and c at a force (its tension fixed);
// the model changed first by `scale` (the FEM's stiffness) and `load` (on the tip's rows).
SensitivityRun runBeam(double scale, const Eigen::Vector3d& load, bool withSensitivity) {
    std::unique_ptr<Scene> scene = Scene::loadText(sensitivityBeam(), "beam.xml");
    Simulation simulation(*scene);
    const auto& constraints = *scene->findComponent("Beam/constraints");
    const auto& fem = dynamic_cast<const SoftForceField&>(*scene->findComponent("Beam/fem")).getForceField();
    auto task = [&] { return dynamic_cast<ConstraintSolverTask*>(simulation.findTask(constraints)); };
    SensitivityRun out;
    RunOptions options;
    options.samples = 2;
    options.outputDirectory = freshDirectory("adaptive-sensitivity").string();
    options.onStart = [&](Simulation&) {
        task()->setCommand(0, {ActuatorCommand::Kind::Displacement, 0.8});
        task()->setCommand(1, {ActuatorCommand::Kind::Displacement, -0.3});
        task()->setCommand(2, {ActuatorCommand::Kind::Force, 40});
        task()->setStiffnessScale(fem, scale);
        task()->setEffectorLoad(load);
    };
    options.progress = [&](const SampleInfo& sample, long last) {
        if (sample.index != last) return;
        out.deltaE = task()->getConstraintSpace().deltaE;
        if (withSensitivity) out.Phi = task()->calcParameterSensitivity({&fem}, true);
    };
    simulation.run(options);
    return out;
}

}  // namespace

// d delta_e / d theta of the model (one solve per parameter with the sample's factor, the held
// cables' lengths fixed, the force-driven cable's tension fixed) equals the central difference
// of the model's equilibrium, for the stiffness scale and each of the tip's three loads, at a
// state away from theta = (1, 0): both the stiffness column (the known loads, gravity and the
// cables, through the body) and the load columns (the Schur complement of the held cables).
TEST(AdaptiveObserver, SensitivityEqualsTheFiniteDifferenceOfTheModel) {
    const double s0 = 1.2;
    const Eigen::Vector3d f0(3, -5, 2);
    const SensitivityRun base = runBeam(s0, f0, true);
    ASSERT_EQ(base.Phi.rows(), 3);
    ASSERT_EQ(base.Phi.cols(), 4);
    Eigen::MatrixXd difference(3, 4);
    const double hs = 1e-4, hf = 1e-2;
    difference.col(0) = (runBeam(s0 + hs, f0, false).deltaE - runBeam(s0 - hs, f0, false).deltaE) / (2 * hs);
    for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(j);
        difference.col(1 + j) = (runBeam(s0, f0 + hf * e, false).deltaE - runBeam(s0, f0 - hf * e, false).deltaE) / (2 * hf);
    }
    for (int j = 0; j < 4; ++j) {
        const double scale = difference.col(j).norm();
        ASSERT_GT(scale, 0) << "column " << j;
        EXPECT_LT((base.Phi.col(j) - difference.col(j)).norm(), 1e-6 * scale)
            << "column " << j << "\nPhi:\n" << base.Phi << "\nfinite difference:\n" << difference;
    }
    // The held cables make the tip stiffer than with all tensions fixed: the load columns are not
    // the plain compliance (a check that the Schur complement is there is the difference itself).
    std::printf("sensitivity: d y / d s = (%.6g %.6g %.6g) mm, |d y / d f| = %.6g mm/mN\n", base.Phi(0, 0), base.Phi(1, 0), base.Phi(2, 0),
                base.Phi.rightCols(3).norm());
}

namespace {

// The control beam with a controller on an adaptive observer; the sensor measures the beam itself
// (enough for the load-time checks). `adaptive`: the AdaptiveObserver's attributes.
std::string adaptiveBeam(const std::string& adaptive, const std::string& controllerExtra = R"( sensor="@mocap")") {
    return controlBeam(fourCables(),
                       R"(<MotionCaptureSensor name="mocap" sigma="0"/>
        <AdaptiveObserver name="adapt" )" + adaptive + R"(/>
        <ObserverClosedLoopController name="controller" mu="0.5" estimator="@adapt")" + controllerExtra + "/>",
                       kTwoSided);
}

}  // namespace

// Bad input stops the load at the attribute (or the element) with what is wrong.
TEST(AdaptiveObserver, BadInput) {
    expectSceneErrorAt(adaptiveBeam(R"(stiffness="nothing")"), "stiffness=", "nothing");
    expectSceneErrorAt(adaptiveBeam(R"(stiffness="Tip/tip")"), "stiffness=", "expected a force field");
    expectSceneErrorAt(adaptiveBeam(R"(stiffnessBounds="1.2 2")"), "stiffnessBounds=", "lower bound <= 1");
    expectSceneErrorAt(adaptiveBeam(R"(stiffnessBounds="0.5")"), "stiffnessBounds=", "lower bound <= 1 and an upper bound >= 1");
    expectSceneErrorAt(adaptiveBeam(R"(effectorLoad="false")"), "<AdaptiveObserver", "estimates nothing");
    expectSceneErrorAt(adaptiveBeam(R"(forgetting="1.5")"), "forgetting=", "1.5");
    expectSceneErrorAt(adaptiveBeam(R"(measurementNoise="0")"), "measurementNoise=", "0");
    expectSceneErrorAt(adaptiveBeam("", ""), "estimator=", "set the controller's 'sensor'");
    // A dynamic observer: the estimator needs equilibria.
    std::string dynamic = adaptiveBeam("");
    dynamic.replace(dynamic.find("<StaticSolver/>"), 15, "<EulerImplicitSolver/>");
    expectSceneErrorAt(dynamic, "<AdaptiveObserver", "needs a quasi-static observer (StaticSolver)");
}
