// The observer-based controllers (Sec. III of the seed paper) on an ideal plant: plant = observer
// (the measurement is the ConstraintSolver's own delta_e), no noise, quasi-static, linear FEM, on
// the control beam of ControlBeam.h. The Lyapunov result (Eq. 22): the error norm contracts by
// |1 - mu| per sample for 0 < mu < 2 and grows beyond; the reference is the linear model of Eq. 7,
// which the FEM beam follows up to its cable-geometry nonlinearity (second order in the step, so
// the measured ratio tends to |1 - mu| as the error shrinks; measured below). Then displacement
// mode (Eq. 23), open loop, saturation without wind-up, moving goals and bad scenes.
#include "ControlBeam.h"

#include "control/ObserverClosedLoopController.h"
#include "control/ObserverController.h"

#include <Eigen/LU>

#include <cmath>
#include <cstdio>

using namespace soro;
using namespace soro::test;

namespace {

// Two-sided cables (they may push: lambda from -1e9 mN), at zero tension at rest, so the beam
// starts at rest with the tip at (100 5 5) and the ideal loop is never saturated.
const std::string kTwoSided = R"(minForce="-1e9")";

std::string controller(double mu, const std::string& mode = "force", const std::string& type = "ObserverClosedLoopController") {
    return "<" + type + " name=\"controller\" mu=\"" + formatValue(mu) + "\" mode=\"" + mode + "\"/>";
}

// A goal at distance e0 (mm) from the rest tip, in the direction (0, 0.6, 0.8).
std::string goalAt(double e0) { return "100 " + formatValue(5 + 0.6 * e0) + " " + formatValue(5 + 0.8 * e0); }

// |e_{k+1}| / |e_k| for the samples with |e_k| > floor.
std::vector<double> contractionRatios(const std::vector<ControlSample>& history, double floor) {
    std::vector<double> ratios;
    for (size_t k = 1; k < history.size(); ++k)
        if (history[k - 1].errorNorm > floor) ratios.push_back(history[k].errorNorm / history[k - 1].errorNorm);
    return ratios;
}

}  // namespace

// ---- The Lyapunov result on the ideal plant, force mode (Eq. 18, 22) ----

TEST(ObserverControl, ForceModeContractsByOneMinusMu) {
    // Small errors (e0 = 1e-5 mm): the nonlinearity (~2e-2 |e| / mm relative at mu = 1.99, see
    // below) is below 1e-6; the floor 1e-7 mm keeps the solver's round-off (~4e-15 mm) out.
    for (double mu : {0.2, 0.5, 0.8, 1.2, 1.5, 1.9, 1.99}) {
        ControlRun run(controlBeam(fourCables(), controller(mu), kTwoSided, goalAt(1e-5)), 12);
        const std::vector<double> ratios = contractionRatios(run.controller().getHistory(), 1e-7);
        ASSERT_GE(ratios.size(), 3u) << mu;
        double worst = 0;
        for (double r : ratios) worst = std::max(worst, std::abs(r / std::abs(1 - mu) - 1));
        EXPECT_LT(worst, 1e-6) << "mu = " << mu;
        std::printf("mu = %.2f: |e_k+1| / |e_k| = %.9f .. (|1 - mu| = %.2f), largest relative deviation %.2e over %zu samples\n", mu,
                    ratios.front(), std::abs(1 - mu), worst, ratios.size());
    }
}

TEST(ObserverControl, ContractionDeviationIsTheNonlinearity) {
    // At e0 = 0.1 mm the ratio deviates from |1 - mu| by a term proportional to |e| (second order
    // in the step: the cable directions turn with the beam): measured 1.3e-3 |e|/mm at mu = 0.5,
    // 1.1e-2 at 1.5, 2.0e-2 at 1.99 (relative). It must shrink with the error, as the theory says.
    for (double mu : {0.5, 1.5, 1.99}) {
        ControlRun run(controlBeam(fourCables(), controller(mu), kTwoSided, goalAt(0.1)), 8);
        const auto& h = run.controller().getHistory();
        for (size_t k = 1; k < h.size(); ++k) {
            const double deviation = std::abs(h[k].errorNorm / h[k - 1].errorNorm / std::abs(1 - mu) - 1);
            EXPECT_LT(deviation, 0.03 * h[k - 1].errorNorm) << "mu = " << mu << ", sample " << k;
        }
    }
}

TEST(ObserverControl, BoundedAtMu199GrowsAtMu21) {
    // mu = 1.99: |e| decreases by 0.99 per sample, never above its start.
    {
        ControlRun run(controlBeam(fourCables(), controller(1.99), kTwoSided, goalAt(1e-3)), 60);
        const auto& s = run.controller().getStatistics();
        EXPECT_LE(s.maxError, s.firstError * (1 + 1e-9));
        EXPECT_NEAR(s.lastError / s.firstError, std::pow(0.99, 60), 1e-3 * std::pow(0.99, 60));
    }
    // mu = 2.1: unstable, |e| grows by 1.1 per sample (V increases: mu (2 - mu) < 0 in Eq. 22).
    {
        ControlRun run(controlBeam(fourCables(), controller(2.1), kTwoSided, goalAt(1e-3)), 30);
        const auto& h = run.controller().getHistory();
        for (size_t k = 1; k < h.size(); ++k) EXPECT_GT(h[k].errorNorm, h[k - 1].errorNorm) << k;
        EXPECT_NEAR(h.back().errorNorm / h.front().errorNorm, std::pow(1.1, 30), 0.01 * std::pow(1.1, 30));
    }
}

TEST(ObserverControl, ConvergesToTheGoalAndSendsForces) {
    ControlRun run(controlBeam(fourCables(), controller(0.8), kTwoSided, goalAt(0.05)), 30);
    const ControlSample& last = run.controller().getLast();
    EXPECT_LT(last.errorNorm, 1e-10);
    for (const ActuatorCommand& c : last.commands) EXPECT_EQ(c.kind, ActuatorCommand::Kind::Force);
    EXPECT_EQ(run.controller().getStatistics().saturatedSamples, 0);
    // The tip is at the goal, measured by the solver.
    EXPECT_LT((run.space().deltaE - Eigen::Vector3d(100, 5.03, 5.04)).norm(), 1e-10);
}

// ---- Displacement mode (Eq. 23) ----

TEST(ObserverControl, DisplacementModeConverges) {
    for (double mu : {0.5, 1.5}) {
        ControlRun run(controlBeam(fourCables(), controller(mu, "displacement"), kTwoSided, goalAt(1e-4)), 25);
        const auto& h = run.controller().getHistory();
        for (const ActuatorCommand& c : h.back().commands) EXPECT_EQ(c.kind, ActuatorCommand::Kind::Displacement);
        const std::vector<double> ratios = contractionRatios(h, 1e-8);
        ASSERT_GE(ratios.size(), 3u);
        for (double r : ratios) EXPECT_NEAR(r, std::abs(1 - mu), 1e-4 * std::abs(1 - mu)) << mu;
        EXPECT_LT(h.back().errorNorm, 1e-4 * std::pow(std::abs(1 - mu), 20));
        std::printf("displacement mode, mu = %.1f: ratio %.9f (|1 - mu| = %.1f)\n", mu, ratios.front(), std::abs(1 - mu));
    }
}

// ---- Open loop (footnote 4): on the ideal plant, identical to the closed loop ----

TEST(ObserverControl, OpenLoopEqualsClosedLoopOnTheIdealPlant) {
    ControlRun closed(controlBeam(fourCables(), controller(0.5), kTwoSided, goalAt(0.05)), 15);
    ControlRun open(controlBeam(fourCables(), controller(0.5, "force", "OpenLoopController"), kTwoSided, goalAt(0.05)), 15);
    const auto &a = closed.controller().getHistory(), &b = open.controller().getHistory();
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].errorNorm, b[k].errorNorm) << k;
    EXPECT_LT(b.back().errorNorm, 1e-5);
    EXPECT_NE(closed.controller().getMeasurementSource().describe().find("ideal plant"), std::string::npos);
}

// ---- The filtered model mismatch (mismatchGain beta < 1, internal model control) ----

namespace {

// The loop's model: W_ea, the effector rows at rest and the goal (mm).
const Eigen::Matrix3d kMismatchW = (Eigen::Matrix3d() << 2.0, 0.3, 0.0, 0.1, 1.0, -0.2, 0.0, 0.4, 0.5).finished();
const Eigen::Vector3d kMismatchRest(1, 2, 3), kMismatchGoal(1.5, 1.0, 3.2);

// The law alone in a loop on the linear model of Eq. 7 with W_ea = W (3 x 3, invertible): the
// model delta_e_{k+1} = delta_e_k + W dlambda_k; the robot's rows y = delta_e_0 + G (delta_e -
// delta_e_0) + b (a gain error G, a constant offset b: what a fixed model misses). Returns
// |y_k - y_d| per sample.
std::vector<double> runMismatchLoop(double mu, double beta, const Eigen::Matrix3d& G, const Eigen::Vector3d& b, int samples,
                                    std::vector<Eigen::VectorXd>* commands = nullptr) {
    ObserverClosedLoopController controller;
    controller.mu.parse(formatValue(mu));
    controller.mismatchGain.parse(formatValue(beta));
    ObserverLaw law(controller);
    ConstraintSpace space;
    const Eigen::Matrix3d& W = kMismatchW;
    space.Wea = W;
    space.Waa = Eigen::Matrix3d::Identity();
    space.deltaA = space.lambda = Eigen::Vector3d::Zero();
    space.deltaE = kMismatchRest;
    space.effectorWeight = Eigen::Vector3d::Ones();
    space.saturated.assign(3, false);
    const Eigen::VectorXd rest = kMismatchRest, goal = kMismatchGoal;
    const std::vector<ActuatorLimits> limits(3, {-1e9, 1e9, -1e9, 1e9, 1e9});
    std::vector<ActuatorCommand> out(3);
    std::vector<double> errors;
    for (int k = 0; k < samples; ++k) {
        const Eigen::VectorXd y = rest + G * (space.deltaE - rest) + b;
        errors.push_back((y - goal).norm());
        law.calcCommands({k, 0.01 * k, 0.01, EffectorMeasurement{0.01 * k, y}, goal, space, limits}, out);
        Eigen::VectorXd lambda(3);
        for (int i = 0; i < 3; ++i) lambda[i] = out[i].value;
        if (commands) commands->push_back(lambda);
        space.deltaE += W * (lambda - space.lambda);
        space.lambda = lambda;
    }
    return errors;
}

}  // namespace

TEST(ObserverControl, MismatchGainFiltersTheModelsMismatch) {
    const Eigen::Vector3d b(0.5, -0.2, 0.3);
    // An exact model up to a constant offset: d is the offset from the first sample on (d_0 = the
    // first mismatch), so the robot contracts by exactly 1 - mu whatever beta (20 samples, as below).
    for (double beta : {0.05, 0.12, 0.5}) {
        const std::vector<double> e = runMismatchLoop(0.5, beta, Eigen::Matrix3d::Identity(), b, 40);
        for (size_t k = 1; k < 20; ++k) EXPECT_NEAR(e[k] / e[k - 1], 0.5, 1e-9) << beta << " " << k;
        EXPECT_LT(e.back(), 1e-10);
    }
    // The first two commands by hand: d_0 = m_0 = b; after the first step the mismatch m_1 = b + (G -
    // I) W dlambda_0, and d_1 = d_0 + beta (m_1 - d_0).
    Eigen::Matrix3d G = Eigen::Vector3d(1.3, 0.8, 1.1).asDiagonal();
    const Eigen::Matrix3d& W = kMismatchW;
    const Eigen::Vector3d &rest = kMismatchRest, &goal = kMismatchGoal;
    const double mu = 0.5, beta = 0.12;
    std::vector<Eigen::VectorXd> commands;
    runMismatchLoop(mu, beta, G, b, 2, &commands);
    const Eigen::Vector3d lambda0 = -mu * W.inverse() * (rest + b - goal);
    EXPECT_LT((commands[0] - lambda0).norm(), 1e-12);
    const Eigen::Vector3d model1 = rest + W * lambda0, m1 = (G - Eigen::Matrix3d::Identity()) * (model1 - rest) + b;
    const Eigen::Vector3d d1 = b + beta * (m1 - b);
    EXPECT_LT((commands[1] - (lambda0 - mu * W.inverse() * (model1 + d1 - goal))).norm(), 1e-12);
    // A gain error too: offset-free (the filtered mismatch is an integral action), to the goal.
    const std::vector<double> e = runMismatchLoop(0.5, 0.12, G, b, 400);
    EXPECT_LT(e.back(), 1e-9);
    // beta = 1 is Eq. 18 with the measurement: the robot's error contracts by 1 - mu G per row.
    // (20 samples: below 1e-6 mm the round-off of the rows, 1e-16 mm, shows in the ratios.)
    const std::vector<double> eq18 = runMismatchLoop(0.5, 1.0, Eigen::Matrix3d::Identity(), b, 20);
    for (size_t k = 1; k < eq18.size(); ++k) EXPECT_NEAR(eq18[k] / eq18[k - 1], 0.5, 1e-9) << k;
}

// ---- Goals in a run ----

TEST(ObserverControl, EffectorGoalByDataLink) {
    // The PositionEffector takes the EffectorGoal's position (effectorGoal="@../goal.position").
    ControlRun run(controlBeam(fourCables(), R"(<EffectorGoal name="goal" position="100 5.02 4.99"/>)" + controller(1.0), kTwoSided,
                               "@../goal.position"),
                   6);
    EXPECT_LT((run.controller().getLast().goal - Eigen::Vector3d(100, 5.02, 4.99)).norm(), 1e-14);
    EXPECT_LT(run.controller().getLast().errorNorm, 1e-8);
}

TEST(ObserverControl, TracksACircle) {
    // A 0.05 mm circle around the rest tip, period 1 s; with mu = 1 the error is the goal's motion
    // over one sample (the command of sample k acts at k+1): 2 r sin(pi dt / T).
    ControlRun run(controlBeam(fourCables(),
                               R"(<CircleTrajectory name="circle" center="100 5 5" radius="0.05" period="1" plane="yz"/>)"
                               R"(<ObserverClosedLoopController name="controller" mu="1" goal="@circle"/>)",
                               kTwoSided),
                   50);
    const auto& h = run.controller().getHistory();
    const double lag = 2 * 0.05 * std::sin(M_PI * 0.01 / 1.0);
    for (size_t k = 3; k < h.size(); ++k) EXPECT_NEAR(h[k].errorNorm, lag, 2e-3 * lag) << k;
}

// ---- Saturation: clamped, flagged, counted, no wind-up ----

TEST(ObserverControl, SaturationWithoutWindUp) {
    // Three one-sided cables (0 <= lambda <= 10 mN). The goal is first 25 mm above the tip
    // (unreachable), then, from t = 0.105 s, the tip position under tensions (6, 4, 5) mN.
    std::vector<ControlCable> cables = threeCables();
    const double reachable[3] = {6, 4, 5};
    Eigen::Vector3d near;
    {
        for (int i = 0; i < 3; ++i) cables[i].attributes = "initialForce=\"" + formatValue(reachable[i]) + "\"";
        ControlRun held(controlBeam(cables, "", ""), 1);
        near = held.space().deltaE;
        for (auto& c : cables) c.attributes.clear();
    }
    const auto dir = freshDirectory("saturation");
    writeFile(dir / "goal.csv", "t,x,y,z\n0,100,5,30\n0.1,100,5,30\n0.105," + formatValue(near[0]) + "," + formatValue(near[1]) + "," +
                                    formatValue(near[2]) + "\n");
    const double mu = 0.5;
    ControlRun run(controlBeam(cables,
                               R"(<WaypointTrajectory name="goal" file=")" + (dir / "goal.csv").string() + R"("/>)"
                               R"(<ObserverClosedLoopController name="controller" mu="0.5" goal="@goal" tensionDistribution="minimumNorm"/>)",
                               R"(maxForce="10")"),
                   30);
    const ControllerTask& task = run.controller();
    const auto& h = task.getHistory();
    // Samples 0-10 (t <= 0.1 s): cable a at its maxForce, b and c at minForce 0, flagged.
    for (size_t k = 0; k <= 10; ++k) {
        EXPECT_TRUE(h[k].saturated) << k;
        EXPECT_EQ(h[k].commands[0].value, 10.0) << k;
        EXPECT_EQ(h[k].commands[1].value, 0.0) << k;
        EXPECT_EQ(h[k].commands[2].value, 0.0) << k;
        EXPECT_TRUE(h[k].clamped[0] && h[k].clamped[1] && h[k].clamped[2]) << k;
    }
    EXPECT_EQ(task.getStatistics().saturatedSamples, 11);
    // No command ever beyond the limits.
    for (const ControlSample& s : h)
        for (const ActuatorCommand& c : s.commands) EXPECT_TRUE(c.value >= 0 && c.value <= 10) << s.sample;
    // Once the goal is reachable, the error contracts by |1 - mu| from the first sample on (a
    // wound-up lambda would first have to come back from beyond the limit).
    for (size_t k = 12; k < 16; ++k) EXPECT_NEAR(h[k].errorNorm / h[k - 1].errorNorm, 1 - mu, 0.01) << k;
    EXPECT_LT(h.back().errorNorm, 1e-6);
    for (size_t k = 11; k < h.size(); ++k) EXPECT_FALSE(h[k].saturated) << k;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(run.space().lambda[i], reachable[i], 1e-4) << i;
}

// ---- The pseudo-inverse ----

TEST(ObserverControl, PseudoInverseIsMinimumNorm) {
    // Full row rank 3 x 4: A^+ = A^T (A A^T)^-1 (Sec. II.B), and A A^+ = I.
    Eigen::MatrixXd A(3, 4);
    A << 1, 2, 0, 1, 0, 1, 3, -1, 2, 0, 1, 1;
    const Eigen::MatrixXd P = calcPseudoInverse(A);
    EXPECT_LT((P - A.transpose() * (A * A.transpose()).inverse()).norm(), 1e-12);
    EXPECT_LT((A * P - Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-12);
    // Rank 1: the dropped direction gives no command (finite, A^+ A A^+ = A^+).
    Eigen::MatrixXd B = Eigen::Vector3d(1, 2, 3) * Eigen::RowVector2d(1, -1);
    const Eigen::MatrixXd Q = calcPseudoInverse(B);
    EXPECT_LT((Q * B * Q - Q).norm(), 1e-12);
    EXPECT_LT((B * Q * B - B).norm(), 1e-12);
    EXPECT_THROW(calcPseudoInverse(A, -1), std::invalid_argument);
}

// ---- Bad scenes ----

TEST(ObserverControl, BadAttributes) {
    auto expect = [](const std::string& ctl, const std::string& token, const std::string& fragment) {
        expectSceneErrorAt(controlBeam(fourCables(), ctl, kTwoSided), token, fragment);
    };
    expect(R"(<ObserverClosedLoopController name="controller" mu="0"/>)", "mu=", "attribute 'mu'");
    expect(R"(<ObserverClosedLoopController name="controller" mu="-0.5"/>)", "mu=", "attribute 'mu'");
    expect(R"(<OpenLoopController name="controller" mode="velocity"/>)", "mode=", "attribute 'mode'");
    expect(R"(<ObserverClosedLoopController name="controller" mismatchGain="0"/>)", "mismatchGain=", "attribute 'mismatchGain'");
    expect(R"(<ObserverClosedLoopController name="controller" mismatchGain="1.5"/>)", "mismatchGain=", "attribute 'mismatchGain'");
    expect(R"(<EffectorGoal name="goal" position="100 5 5  100 5 6"/><ObserverClosedLoopController name="controller" goal="@goal"/>)",
           "goal=\"@goal\"", "EffectorGoal 'goal' gives 2 positions, but ConstraintSolver 'constraints' has 1 effector points");
    expect(R"(<ObserverClosedLoopController name="controller" goal="@constraints"/>)", "goal=", "expected a Goal");
}

TEST(ObserverControl, BadModeMessageListsTheChoices) {
    try {
        Scene::loadText(controlBeam(fourCables(), R"(<ObserverClosedLoopController mode="velocity"/>)", kTwoSided), "bad.xml");
        ADD_FAILURE() << "expected an error";
    } catch (const SceneError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("force"), std::string::npos) << what;
        EXPECT_NE(what.find("displacement"), std::string::npos) << what;
    }
}

// ---- Effector weights (PositionEffector weight: weighted least squares) ----

namespace {

// The control beam with two cables (north, east: m = 2) and a second effector at mid-span, both
// effectors on their y and z rows: 4 rows that two tensions cannot all meet, with goals pulling the
// tip up and the middle down; `tipWeight` on the tip effector.
std::string twoEffectorBeam(const std::string& tipWeight) {
    std::string xml = controlBeam({{"north", 5, 9}, {"east", 9, 5}}, controller(0.5), kTwoSided, "100 6 6.5");
    const std::string tip = R"(<PositionEffector name="tip" )";
    xml.replace(xml.find(tip), tip.size(), tip + "useDirections=\"0 1 1\" weight=\"" + tipWeight + "\" ");
    const std::string end = "    </Node>\n</Node>";
    xml.replace(xml.rfind(end), end.size(), R"(        <Node name="Mid">
            <MechanicalObject name="points" position="50 5 5"/>
            <PositionEffector name="mid" useDirections="0 1 1" effectorGoal="50 4.5 4.25"/>
            <BarycentricMapping/>
        </Node>
)" + end);
    return xml;
}

// |delta_e - goal| of the tip rows (0-1) and of the mid-span rows (2-3) at the last sample, mm.
std::pair<double, double> effectorErrors(const ControlRun& run) {
    const ConstraintSpace& s = run.space();
    const Eigen::VectorXd e = s.deltaE - s.effectorGoal;
    return {e.head<2>().norm(), e.tail<2>().norm()};
}

}  // namespace

TEST(ObserverControl, AWeightedEffectorDominatesTheLeastSquaresSolution) {
    const ControlRun equal(twoEffectorBeam("1"), 40), weighted(twoEffectorBeam("100"), 40);
    ASSERT_EQ(weighted.space().effectorWeight.size(), 4);
    EXPECT_EQ(weighted.space().effectorWeight[0], 100.0);
    EXPECT_EQ(weighted.space().effectorWeight[2], 1.0);
    const auto [tipEqual, midEqual] = effectorErrors(equal);
    const auto [tipWeighted, midWeighted] = effectorErrors(weighted);
    std::printf("weights 1/1: tip error %.4g mm, mid %.4g mm; 100/1: tip %.4g mm, mid %.4g mm\n", tipEqual, midEqual, tipWeighted,
                midWeighted);
    // The heavier tip is followed more closely, at the expense of the middle.
    EXPECT_LT(tipWeighted, 0.2 * tipEqual);
    EXPECT_GT(midWeighted, midEqual);
    // The fixed point of the weighted law is the weighted least-squares one: W_ea^T S^2 e = 0.
    const ConstraintSpace& s = weighted.space();
    const Eigen::VectorXd e = s.deltaE - s.effectorGoal;
    EXPECT_LT((s.Wea.transpose() * s.effectorWeight.asDiagonal() * e).norm(), 1e-3 * (s.Wea.transpose() * e).norm());
}
