// The controller's sampling (period T as a multiple of the scene's dt, startTime) and the bounded
// tension distribution of the observer laws, on the control beam (ControlBeam.h, ideal plant).
// Second methods: a run at dt = T without a period; the linear model of Eq. 7 (contraction by
// |1 - mu|); the same goal with the minimum-norm law, which saturates.
#include "ControlBeam.h"

#include <algorithm>
#include <cmath>

using namespace soro;
using namespace soro::test;

namespace {

const std::string kTwoSided = R"(minForce="-1e9")";

std::string withDt(std::string xml, double dt) {
    xml.replace(xml.find(R"(dt="0.01")"), 9, "dt=\"" + formatValue(dt) + "\"");
    return xml;
}

std::string goalText(const Eigen::VectorXd& g) { return formatValue(g[0]) + " " + formatValue(g[1]) + " " + formatValue(g[2]); }

}  // namespace

TEST(ControlSampling, PeriodOfThreeSamplesEqualsARunAtThatDt) {
    // dt = 0.01 s with period 0.03 s against dt = 0.03 s: the quasi-static observer solves at the
    // control samples only, so both give the same error history at the same times.
    const std::string goal = "100 5.3 5.4";
    ControlRun slow(withDt(controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5"/>)", kTwoSided, goal), 0.03),
                    10);
    ControlRun fast(controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5" period="0.03"/>)", kTwoSided, goal),
                    30);
    const auto& a = slow.controller().getHistory();
    const auto& b = fast.controller().getHistory();
    ASSERT_EQ(a.size(), 11u);
    ASSERT_EQ(b.size(), 11u);  // samples 0, 3, ..., 30
    for (size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(b[k].sample, static_cast<long>(3 * k));
        EXPECT_NEAR(b[k].time, a[k].time, 1e-12);
        EXPECT_NEAR(b[k].errorNorm, a[k].errorNorm, 1e-12 + 1e-9 * a[k].errorNorm) << k;
    }
    EXPECT_LT(b.back().errorNorm, 1e-3 * b.front().errorNorm);
    // The observer last solved at the last control sample.
    EXPECT_EQ(fast.space().sample, 30);
}

TEST(ControlSampling, StartTimeHoldsTheInitialTensions) {
    // Before startTime the controller does nothing and the cables keep their initialForce.
    ControlRun run(controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5" startTime="0.05"/>)",
                               kTwoSided + R"( initialForce="3")", "100 5.3 5.4"),
                   4);
    EXPECT_TRUE(run.controller().getHistory().empty());
    for (int i = 0; i < 4; ++i) EXPECT_EQ(run.space().lambda[i], 3.0);
    ControlRun later(controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5" startTime="0.05"/>)",
                                 kTwoSided + R"( initialForce="3")", "100 5.3 5.4"),
                     20);
    const auto& h = later.controller().getHistory();
    ASSERT_EQ(h.size(), 16u);  // samples 5 ... 20
    EXPECT_EQ(h.front().sample, 5);
    // From there the loop contracts by |1 - mu| (within the beam's nonlinearity, which shrinks with the error).
    for (size_t k = 1; k < 6; ++k) EXPECT_NEAR(h[k].errorNorm / h[k - 1].errorNorm, 0.5, 2e-2) << k;
    EXPECT_LT(std::abs(h[5].errorNorm / h[4].errorNorm - 0.5), std::abs(h[1].errorNorm / h[0].errorNorm - 0.5));
}

TEST(ControlSampling, GoalsRelativeToTheStartAreOffsetsFromTheFirstMeasurement) {
    // The tip where control starts (t = 0.05 s, cables held at 3 mN since t = 0), solved by the
    // observer of a run that stops there; then goals with origin="start" are offsets from it.
    const std::string held = R"(minForce="-1e9" initialForce="3")";
    ControlRun rest(controlBeam(threeCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5" startTime="0.05"/>)", held), 5);
    const Eigen::VectorXd start = rest.space().deltaE;
    ASSERT_GT((start - Eigen::Vector3d(100, 5, 5)).norm(), 1e-2) << start.transpose();  // the tensions moved the tip

    // A fixed offset: the loop ends at start + offset.
    const Eigen::Vector3d offset(0, 0.03, -0.04);
    ControlRun fixed(controlBeam(threeCables(),
                                 R"(<EffectorGoal name="goal" origin="start" position="0 0.03 -0.04"/>)"
                                 R"(<ObserverClosedLoopController name="controller" mu="0.8" startTime="0.05" goal="@goal"/>)",
                                 held),
                     40);
    const auto& h = fixed.controller().getHistory();
    EXPECT_LT((h.front().measured - start).norm(), 1e-12);
    EXPECT_LT((h.front().goal - (start + offset)).norm(), 1e-12);
    EXPECT_LT((fixed.space().deltaE - (start + offset)).norm(), 1e-8);

    // A circle about the start: centre and points move by the start position.
    ControlRun circle(controlBeam(threeCables(),
                                  R"(<CircleTrajectory name="goal" origin="start" center="0 0 0.01" radius="0.02" period="1" plane="yz"/>)"
                                  R"(<ObserverClosedLoopController name="controller" mu="0.8" startTime="0.05" goal="@goal"/>)",
                                  held),
                      10);
    for (const ControlSample& s : circle.controller().getHistory()) {
        const double theta = 2 * M_PI * s.time;
        const Eigen::Vector3d expected = start + Eigen::Vector3d(0, 0.02 * std::cos(theta), 0.01 + 0.02 * std::sin(theta));
        EXPECT_LT((s.goal - expected).norm(), 1e-12) << s.time;
    }
}

TEST(ControlSampling, BadPeriods) {
    auto expect = [](const std::string& controller, const std::string& fragment) {
        expectSceneErrorAt(controlBeam(fourCables(), controller, kTwoSided), "period=", fragment);
    };
    expect(R"(<ObserverClosedLoopController name="controller" period="0.025"/>)",
           "attribute 'period': the sampling period must be an integer multiple of the scene's dt (0.01 s), got 0.025 s");
    expect(R"(<ObserverClosedLoopController name="controller" period="-1"/>)", "attribute 'period'");
    std::string dynamic = controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" period="0.02"/>)", kTwoSided);
    dynamic.replace(dynamic.find("<StaticSolver/>"), 15, R"(<EulerImplicitSolver rayleighMass="1"/>)");
    expectSceneErrorAt(dynamic, "period=", "a period longer than the scene's dt needs a quasi-static observer (StaticSolver)");
}

// ---- Bounded tension distribution (ObserverController.h) ----

namespace {

// Four one-sided cables at 10 mN; the goal is the tip moved by W_ea (16, 0, -16, 0) mN (north
// pulled, south released by 16 mN): the minimum-norm law asks the south cable for -8 mN by its
// second sample. Control starts at sample 1, when the observer has solved with the tensions
// (sample 0 is the body at rest). The null space of W_ea (north + south - east - west: both pairs shorten the beam
// alike) lets the bounded law keep every tension >= 0 and still contract by |1 - mu|.
struct RedundancyCase {
    std::string goal;
    RedundancyCase() {
        ControlRun rest(controlBeam(fourCables(), "", R"(initialForce="10")"), 1);
        const Eigen::Vector4d d(16, 0, -16, 0);
        goal = goalText(rest.space().deltaE + rest.space().Wea * d);
    }
    std::string scene(const std::string& distribution) const {
        return controlBeam(fourCables(),
                           R"(<ObserverClosedLoopController name="controller" mu="0.5" startTime="0.01" tensionDistribution=")" + distribution +
                               R"("/>)",
                           R"(initialForce="10")", goal);
    }
};

}  // namespace

TEST(ObserverControl, BoundedDistributionUsesTheRedundancy) {
    const RedundancyCase c;
    ControlRun run(c.scene("bounded"), 40);
    const auto& h = run.controller().getHistory();
    double lowestSide = 10;
    for (const ControlSample& s : h) {
        EXPECT_FALSE(s.saturated) << s.sample;
        for (const ActuatorCommand& command : s.commands) EXPECT_GE(command.value, -1e-9) << s.sample;
        lowestSide = std::min({lowestSide, s.commands[1].value, s.commands[3].value});
    }
    // The error contracts by 1 - mu (the beam's nonlinearity is second order in the step).
    for (size_t k = 1; k < 10; ++k) EXPECT_NEAR(h[k].errorNorm / h[k - 1].errorNorm, 0.5, 2e-2) << k;
    EXPECT_LT(h.back().errorNorm, 1e-7);
    // The side cables gave up tension for the south one.
    EXPECT_LT(lowestSide, 9.0);
    EXPECT_NEAR(run.space().lambda[2], 0.0, 1e-6);

    // The minimum-norm law on the same goal: clamped, flagged, and no longer |1 - mu|.
    ControlRun clamped(c.scene("minimumNorm"), 40);
    const auto& g = clamped.controller().getHistory();
    EXPECT_GT(clamped.controller().getStatistics().saturatedSamples, 0);
    double worst = 0;
    for (size_t k = 2; k < 10; ++k) worst = std::max(worst, g[k].errorNorm / g[k - 1].errorNorm);
    EXPECT_GT(worst, 0.6);
}

TEST(ObserverControl, BoundedDistributionEqualsEq18InsideTheLimits) {
    // Two-sided cables: the limits never bind, so both distributions give the same commands.
    const std::string goal = "100 5.3 5.4";
    ControlRun a(controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5"/>)", kTwoSided, goal), 10);
    ControlRun b(controlBeam(fourCables(), R"(<ObserverClosedLoopController name="controller" mu="0.5" tensionDistribution="minimumNorm"/>)",
                             kTwoSided, goal),
                 10);
    for (size_t k = 0; k < a.controller().getHistory().size(); ++k)
        for (int i = 0; i < 4; ++i)
            EXPECT_EQ(a.controller().getHistory()[k].commands[i].value, b.controller().getHistory()[k].commands[i].value) << k;
}
