// The constraint pipeline on a cantilever with a cable: W_aa and W_ea against finite differences,
// displacement targets, slack cables, force limits, Eq. 7-8.
#include "CableBeam.h"

#include "constraint/ConstraintSolver.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <Eigen/Eigenvalues>

using namespace soro;
using namespace soro::test;

namespace {

using Result = BeamResult;
Result run(const std::string& xml, long samples) { return runBeamScene(xml, samples, "cables"); }

// A two-sided cable (SOFA-like) pulled with a given tension.
std::string force(double f) { return "valueType=\"force\" minForce=\"-1e9\" value=\"" + formatValue(f) + "\""; }

}  // namespace

TEST(Constraint, ComplianceMatchesFiniteDifferencesLinear) {
    // Reference: central differences of the measured delta_a and delta_e (solved, not predicted)
    // with respect to each tension, around the rest state (two-sided cables so that -eps is
    // allowed). W is evaluated at the rest configuration there.
    const double f0 = 0, eps = 1e-3;
    Result base = run(cableBeam("small", force(f0), force(f0)), 1);
    const Eigen::MatrixXd& Waa = base.space.Waa;
    const Eigen::MatrixXd& Wea = base.space.Wea;
    ASSERT_EQ(Waa.rows(), 2);
    ASSERT_EQ(Wea.rows(), 3);
    for (int j = 0; j < 2; ++j) {
        auto plus = run(cableBeam("small", force(f0 + (j == 0) * eps), force(f0 + (j == 1) * eps)), 1).space;
        auto minus = run(cableBeam("small", force(f0 - (j == 0) * eps), force(f0 - (j == 1) * eps)), 1).space;
        Eigen::VectorXd dA = (plus.deltaA - minus.deltaA) / (2 * eps), dE = (plus.deltaE - minus.deltaE) / (2 * eps);
        EXPECT_LT((dA - Waa.col(j)).norm(), 1e-6 * Waa.col(j).norm()) << "column " << j << "\nFD " << dA.transpose()
                                                                        << "\nW  " << Waa.col(j).transpose();
        EXPECT_LT((dE - Wea.col(j)).norm(), 1e-6 * Wea.col(j).norm()) << "column " << j;
    }
    // W_aa symmetric positive definite.
    EXPECT_LT((Waa - Waa.transpose()).norm(), 1e-10 * Waa.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(Waa);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0);
}

TEST(Constraint, ComplianceMatchesFiniteDifferencesCorotational) {
    const double f0 = 0, eps = 1e-3;
    Result base = run(cableBeam("large", force(f0), force(f0)), 1);
    for (int j = 0; j < 2; ++j) {
        auto plus = run(cableBeam("large", force(f0 + (j == 0) * eps), force(f0 + (j == 1) * eps)), 1).space;
        auto minus = run(cableBeam("large", force(f0 - (j == 0) * eps), force(f0 - (j == 1) * eps)), 1).space;
        Eigen::VectorXd dA = (plus.deltaA - minus.deltaA) / (2 * eps), dE = (plus.deltaE - minus.deltaE) / (2 * eps);
        EXPECT_LT((dA - base.space.Waa.col(j)).norm(), 1e-4 * base.space.Waa.col(j).norm()) << "column " << j;
        EXPECT_LT((dE - base.space.Wea.col(j)).norm(), 1e-4 * base.space.Wea.col(j).norm()) << "column " << j;
    }
}

TEST(Constraint, DisplacementTargetIsReached) {
    // Each sample solves the linearized problem at the free configuration; with a constant
    // target the samples converge to the exact (nonlinear) equilibrium: delta_a = target.
    Result linear = run(cableBeam("small", "value=\"0.2\"", "value=\"0\" minForce=\"-1e9\""), 6);
    EXPECT_NEAR(linear.space.deltaA[0], 0.2, 1e-6);
    EXPECT_NEAR(linear.space.deltaA[1], 0.0, 1e-6);
    EXPECT_GT(linear.space.lambda[0], 0);
    Result corotational = run(cableBeam("large", "value=\"1\"", "value=\"0\" minForce=\"-1e9\""), 8);
    EXPECT_NEAR(corotational.space.deltaA[0], 1.0, 1e-6);
    EXPECT_NEAR(corotational.space.deltaA[1], 0.0, 1e-6);
    // Pulling the top cable bends the tip up (the effector starts at z = 5).
    EXPECT_GT(corotational.space.deltaE[2], 5.0 + 1.0);
}

TEST(Constraint, PushingCommandLeavesTheCableSlack) {
    Result r = run(cableBeam("small", "value=\"-1\"", "value=\"0\""), 1);
    EXPECT_EQ(r.space.lambda[0], 0.0);
    EXPECT_GT(r.space.deltaA[0], -1.0);  // the cable is shorter than commanded: slack
    EXPECT_TRUE(r.space.saturated[0]);
}

TEST(Constraint, ForceLimitHolds) {
    Result r = run(cableBeam("small", "value=\"5\" maxForce=\"3\"", "value=\"0\""), 1);
    EXPECT_DOUBLE_EQ(r.space.lambda[0], 3.0);
    EXPECT_LT(r.space.deltaA[0], 5.0);
    EXPECT_TRUE(r.space.saturated[0]);
}

TEST(Constraint, DisplacementLimitsHold) {
    Result r = run(cableBeam("large", "value=\"1\" maxPositiveDisp=\"0.3\"", "value=\"0\""), 6);
    EXPECT_NEAR(r.space.deltaA[0], 0.3, 1e-6);
    EXPECT_TRUE(r.space.saturated[0]);
    // 0.1 mm per sample: after 3 samples at most 0.3 mm, whatever the target.
    Result v = run(cableBeam("large", "value=\"1\" maxDispVariation=\"0.1\"", "value=\"0\""), 3);
    EXPECT_LE(v.space.deltaA[0], 0.3 + 1e-6);
    EXPECT_GT(v.space.deltaA[0], 0.25);
    EXPECT_TRUE(v.space.saturated[0]);
}

TEST(Constraint, DynamicSolverUsesTheSameFlow) {
    // With EulerImplicitSolver the W are H A^-1 H^T; lambda stays a force and the target is met.
    Result r = run(cableBeam("large", "value=\"0.5\"", "value=\"0\" minForce=\"-1e9\"", "<EulerImplicitSolver rayleighStiffness=\"0.1\"/>"), 20);
    EXPECT_NEAR(r.space.deltaA[0], 0.5, 1e-6);
    EXPECT_GT(r.space.lambda[0], 0);
}

TEST(Constraint, Eq7And8PredictOneSample) {
    // Within one run: converge at 10 mN, then change the tension by dlambda for one sample (the
    // quasi-static sample ends at the new exact equilibrium) and compare the measured change of
    // delta_e and delta_a with W_ea dlambda and W_aa dlambda, W from the sample before (Eq. 7-8).
    // The discrete-time model's error must vanish to first order: halving dlambda halves it.
    // Formulation energy: W = H K^-1 H^T predicts to first order only with K the derivative of the
    // force (with SOFA's R K0 R^T the error stays ~15%: it leaves out the rotation terms).
    std::vector<double> errorsE, errorsA;
    for (double step : {2.0, 1.0, 0.5, 0.25}) {
        auto scene = Scene::loadText(cableBeam("large/energy", force(10), force(10)), "eq7.xml");
        Simulation simulation(*scene);
        auto* solver = scene->findComponent("Beam/constraints");
        ConstraintSpace before, after;
        RunOptions options;
        options.samples = 12;
        options.outputDirectory = freshDirectory("eq7").string();
        options.progress = [&](const SampleInfo& s, long) {
            auto* task = dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*solver));
            if (s.index == 10) {
                before = task->getConstraintSpace();
                task->setCommand(0, {ActuatorCommand::Kind::Force, 10 + step});
            }
            if (s.index == 11) after = task->getConstraintSpace();
        };
        simulation.run(options);
        Eigen::VectorXd dE = after.deltaE - before.deltaE, dA = after.deltaA - before.deltaA;
        errorsE.push_back((dE - before.Wea.col(0) * step).norm() / dE.norm());
        errorsA.push_back((dA - before.Waa.col(0) * step).norm() / dA.norm());
        std::printf("Eq. 7/8: dlambda %.2f mN: relative error of W_ea dlambda %.3e, of W_aa dlambda %.3e\n", step,
                    errorsE.back(), errorsA.back());
    }
    for (size_t i = 1; i < errorsA.size(); ++i) {
        EXPECT_NEAR(errorsE[i] / errorsE[i - 1], 0.5, 0.05);
        EXPECT_NEAR(errorsA[i] / errorsA[i - 1], 0.5, 0.05);
    }
}

TEST(Constraint, ModifiedNewtonReachesTheSameEquilibrium) {
    // Corotational beam, a 60 mN pull (the tip moves by 2.3 mm) and a displacement target:
    // full Newton (a tangent per iteration) and modified Newton (newtonRefactorEvery = 4 and 100:
    // the factor of the first iteration held) solve the same equilibrium, to the tolerance.
    auto scene = [](int every) {
        std::string xml = cableBeam("large", force(60), R"(valueType="displacement" minForce="-1e9" value="1")");
        xml.replace(xml.find(R"(<ConstraintSolver name="constraints"/>)"), 38,
                    R"(<ConstraintSolver name="constraints" tolerance="1e-10" newtonIterations="400" newtonRefactorEvery=")" + std::to_string(every) +
                        R"("/>)");
        return xml;
    };
    const Result full = run(scene(1), 1);
    for (int every : {4, 100}) {
        const Result modified = run(scene(every), 1);
        EXPECT_LT((modified.x - full.x).lpNorm<Eigen::Infinity>(), 1e-8) << every;
        EXPECT_NEAR(modified.space.lambda[1], full.space.lambda[1], 1e-7 * std::abs(full.space.lambda[1])) << every;
        EXPECT_NEAR(modified.space.deltaA[1], 1.0, 1e-8) << every;
        EXPECT_GT(modified.space.newtonIterations, full.space.newtonIterations) << every;
    }
    EXPECT_GT((full.space.deltaE - Eigen::Vector3d(100, 5, 5)).norm(), 2.0);
}

TEST(Constraint, LargePullReachesThePathIndependentEquilibrium) {
    // 400 mN at once on the corotational beam (the tip moves by more than 10 mm; Newton with the
    // approximate corotational tangent overshoots and is damped): the equilibrium is the one
    // reached through 200 mN first (quasi-static elasticity has no path dependence).
    const std::string xml = [] {
        std::string s = cableBeam("large", force(400), R"(valueType="displacement" minForce="-1e9" value="0")");
        s.replace(s.find(R"(<ConstraintSolver name="constraints"/>)"), 38, R"(<ConstraintSolver name="constraints" tolerance="1e-7" newtonIterations="300"/>)");
        return s;
    }();
    const Result once = run(xml, 1);
    auto scene = Scene::loadText(xml, "cables.xml");
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 0;
    options.outputDirectory = freshDirectory("cables-path").string();
    simulation.run(options);
    for (const double f : {200.0, 400.0}) {
        dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*scene->findComponent("Beam/constraints")))
            ->setCommand(0, {ActuatorCommand::Kind::Force, f});
        options.samples = 1;
        simulation.run(options);
    }
    const Eigen::VectorXd x = dynamic_cast<MechanicalObject*>(scene->findComponent("Beam/dofs"))->getState(simulation.getState()).x;
    // Both stop when a correction is below 1e-7 mm; the linear convergence of the corotational
    // tangent (a rate of about 0.7) leaves them within a few times that of the equilibrium.
    EXPECT_LT((once.x - x).lpNorm<Eigen::Infinity>(), 1e-6);
    EXPECT_EQ(once.space.lambda[0], 400);
    EXPECT_GT((once.space.deltaE - Eigen::Vector3d(100, 5, 5)).norm(), 10.0);
}

TEST(Constraint, ContinuationSolvesAPullThatOneNewtonSolveCannot) {
    // The corotational beam held by two-sided cables along one side and the bottom, its top cable
    // shortened 6 mm at once: the tip moves by about 33 mm and twists. The approximate tangent
    // converges linearly there; with the line search on the overshooting corrections one Newton
    // solve reaches the equilibrium, in many iterations (with the fixed halving it used to make
    // W_aa indefinite at an iterate). With few iterations per solve it does not; with
    // continuationPieces the sample is walked in pieces, and reaches the equilibrium of six
    // samples of 1 mm each (quasi-static elasticity has no path dependence). Formulation energy: the
    // exact tangent these iteration counts were measured with (SOFA's R K0 R^T converges more slowly).
    auto beam = [](const std::string& solverAttributes, const std::string& northAttributes) {
        const std::string twoSided = R"(value="0" minForce="-1e9")";
        std::string s = cableBeamScene("large/energy", {{"North", "north", "50 5 9  99 5 9", "-10 5 9", northAttributes},
                                                 {"East", "east", "50 9 5  99 9 5", "-10 9 5", twoSided},
                                                 {"Bottom", "bottom", "50 5 1  99 5 1", "-10 5 1", twoSided}});
        s.replace(s.find(R"(<ConstraintSolver name="constraints"/>)"), 38,
                  R"(<ConstraintSolver name="constraints" tolerance="1e-9" )" + solverAttributes + "/>");
        return s;
    };
    const std::string atOnce = R"(value="6" minForce="-1e9")";
    const Result whole = run(beam(R"(newtonIterations="200" continuationPieces="1")", atOnce), 1);
    std::printf("one piece: %d Newton iterations\n", whole.space.newtonIterations);
    try {
        run(beam(R"(newtonIterations="50" continuationPieces="1")", atOnce), 1);
        ADD_FAILURE() << "expected the one-piece solve in 50 iterations to fail";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("the constrained Newton iterations did not converge at sample 1 (corrections, mm: "),
                  std::string::npos)
            << e.what();
    }
    const Result pieces = run(beam(R"(newtonIterations="50" continuationPieces="32")", atOnce), 1);
    std::printf("in pieces: %d Newton iterations\n", pieces.space.newtonIterations);
    const Result steps = run(beam(R"(newtonIterations="200" continuationPieces="1")", R"(value="6" minForce="-1e9" maxDispVariation="1")"), 6);
    EXPECT_NEAR(pieces.space.deltaA[0], 6, 1e-9);
    EXPECT_NEAR(steps.space.deltaA[0], 6, 1e-9);
    EXPECT_NEAR(whole.space.deltaA[0], 6, 1e-9);
    EXPECT_GT((pieces.space.deltaE - Eigen::Vector3d(100, 5, 5)).norm(), 30.0);
    EXPECT_LT((pieces.x - steps.x).lpNorm<Eigen::Infinity>(), 1e-7);
    EXPECT_LT((whole.x - steps.x).lpNorm<Eigen::Infinity>(), 1e-7);
}

TEST(Constraint, SharedStateAndSpaceStayAsTheyWere) {
    // Simulation::shareState and ConstraintSolverTask::shareConstraintSpace (the Python module's
    // views): a shared State or space is never changed by the samples that follow (they write
    // into new ones), outlives the run and the simulation, and an unshared one is reused in place.
    auto scene = Scene::loadText(cableBeam("large", force(10), force(10)), "shared.xml");
    const auto* solver = scene->findComponent("Beam/constraints");
    const auto* body = dynamic_cast<const MechanicalObject*>(scene->findComponent("Beam/dofs"));
    std::shared_ptr<const SimTK::State> state;
    std::shared_ptr<const ConstraintSpace> space;
    ConstraintSpace spaceCopy;
    Eigen::VectorXd xCopy;
    {
        Simulation simulation(*scene);
        RunOptions options;
        options.outputDirectory = freshDirectory("shared").string();
        simulation.begin(options);
        simulation.advanceTo(3);
        auto* task = dynamic_cast<ConstraintSolverTask*>(simulation.findTask(*solver));
        state = simulation.shareState();
        space = task->shareConstraintSpace();
        EXPECT_EQ(state.get(), &simulation.getState());
        EXPECT_EQ(space.get(), &task->getConstraintSpace());
        spaceCopy = *space;
        xCopy = body->getState(*state).x;

        task->setCommand(0, {ActuatorCommand::Kind::Force, 30});  // the next samples move the beam
        simulation.advanceTo(6);
        EXPECT_NE(state.get(), &simulation.getState());
        EXPECT_NE(space.get(), &task->getConstraintSpace());
        EXPECT_EQ(space->sample, 3);
        EXPECT_EQ(task->getConstraintSpace().sample, 6);
        EXPECT_GT((task->getConstraintSpace().lambda - spaceCopy.lambda).norm(), 1.0);
        EXPECT_GT((body->getState(simulation.getState()).x - xCopy).norm(), 1e-3);

        // Unshared, the current State and space are written in place: no new ones per sample.
        const SimTK::State* current = &simulation.getState();
        const ConstraintSpace* currentSpace = &task->getConstraintSpace();
        simulation.advanceTo(8);
        EXPECT_EQ(current, &simulation.getState());
        EXPECT_EQ(currentSpace, &task->getConstraintSpace());
        simulation.end();
        simulation.reset();
    }
    // The simulation is gone: the shared ones still hold sample 3, bit for bit.
    EXPECT_EQ(state->getTime(), spaceCopy.time);
    EXPECT_EQ(body->getState(*state).x, xCopy);
    EXPECT_EQ(space->Wea, spaceCopy.Wea);
    EXPECT_EQ(space->Waa, spaceCopy.Waa);
    EXPECT_EQ(space->lambda, spaceCopy.lambda);
    EXPECT_EQ(space->deltaE, spaceCopy.deltaE);
}
