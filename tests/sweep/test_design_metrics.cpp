// Design metrics (sweep/DesignMetrics.h) on the sweep beam, whose tip moves affinely with the
// cable shortenings (d = 0.005 mm): against a second method, the finite-difference Jacobian
// J_fd (one cable shortened at a time): the rest singular values, every workspace point
// y0 + J_fd d_k, the hull volume and extents of those predicted points, and the closed loop's
// samples to converge from e_{k+1} = (1 - mu) e_k (Eq. 22-23).
#include "../core/SceneTestUtil.h"
#include "SweepBeam.h"
#include "constraint/ConstraintSolver.h"
#include "mesh/ConvexHull.h"
#include "solver/Simulation.h"
#include "sweep/DesignMetrics.h"
#include "sweep/SweepRunner.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace soro;
using namespace soro::sweep;
using namespace soro::test;

namespace {

// The tip after one quasi-static sample with the cables' displacement values (the scene without
// its controller).
Eigen::Vector3d tipWith(const std::string& scene, double north, double east, double bottom) {
    SceneOptions options;
    options.overrides = {{"Beam/North/north.value", std::to_string(north)},
                         {"Beam/East/east.value", std::to_string(east)},
                         {"Beam/Bottom/bottom.value", std::to_string(bottom)}};
    auto s = Scene::loadFile(scene, options);
    Simulation simulation(*s);
    RunOptions run;
    run.samples = 1;
    run.quiet = true;
    run.outputDirectory = (std::filesystem::path(scene).parent_path() / "tip").string();
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();
    run.progress = [&](const SampleInfo& sample, long) {
        auto* task = dynamic_cast<const ConstraintSolverTask*>(simulation.findTask(*s->findComponent("Beam/constraints")));
        if (sample.index == 1) tip = task->getConstraintSpace().deltaE;
    };
    simulation.run(run);
    return tip;
}

double metric(const SweepFile& sweep, const Evaluation& e, const std::string& name) {
    const auto names = getMetricNames(sweep);
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return it == names.end() ? NAN : e.metrics[static_cast<size_t>(it - names.begin())];
}

}  // namespace

TEST(DesignMetrics, LinearBeamAgainstTheFiniteDifferenceJacobian) {
    const auto dir = freshDirectory("design-metrics");
    writeSweepBeamScene(dir);
    const std::string scene = writeSweepBeamScene(dir, false).string();
    const double tolerance = 1e-6;  // mm, of the closed loop
    writeFile(dir / "sweep.xml", sweepXml("seed=\"11\"", R"(    <Parameter name="via" values="50"/>
    <Set path="Beam/North/points.position" value="{via} 5 9  99 5 9"/>
    <Workspace samples="60" nearSingular="1e-12"/>
    <Accuracy controller="Beam/controller" targets="3" samples="40" tolerance="1e-6"/>
)"));
    SweepPlan plan((dir / "sweep.xml").string());
    const SweepFile& sweep = plan.getSweep();

    // The second method: J_fd by central differences of single cable shortenings.
    const double h = kSweepBeamRange / 2;
    const Eigen::Vector3d y0 = tipWith(scene, 0, 0, 0);
    Eigen::Matrix3d J;
    J.col(0) = (tipWith(scene, h, 0, 0) - tipWith(scene, -h, 0, 0)) / (2 * h);
    J.col(1) = (tipWith(scene, 0, h, 0) - tipWith(scene, 0, -h, 0)) / (2 * h);
    J.col(2) = (tipWith(scene, 0, 0, h) - tipWith(scene, 0, 0, -h)) / (2 * h);
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(J).singularValues();

    // The nominal design: its workspace gives the targets; then the variant (the same design).
    auto nominal = plan.buildNominal();
    checkSceneForSweep(*nominal, sweep);
    const Evaluation first = evaluateDesign(*nominal, sweep, {});
    const std::vector<Eigen::VectorXd> targets = chooseTargets(sweep, first);
    ASSERT_EQ(targets.size(), 3u);
    auto scene0 = plan.buildVariant(plan.getVariants()[0]);
    const Evaluation e = evaluateDesign(*scene0, sweep, targets);

    // Rest: the singular values of J (J = W_ea W_aa^-1 on an affine model equals J_fd).
    EXPECT_NEAR(metric(sweep, e, "sv_max_J"), sv[0], 1e-4 * sv[0]);
    EXPECT_NEAR(metric(sweep, e, "sv_min_J"), sv[2], 1e-4 * sv[0]);
    EXPECT_NEAR(metric(sweep, e, "manipulability"), sv.prod(), 1e-3 * sv.prod());
    EXPECT_EQ(metric(sweep, e, "rank_J"), 3);

    // Workspace: the same draws as the metric (uniform in [-d, d], mt19937_64 seeded by the
    // sweep's seed, cable by cable), mapped by J_fd.
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Eigen::Vector3d> predicted;
    for (int k = 0; k < 60; ++k) {
        Eigen::Vector3d d;
        for (int i = 0; i < 3; ++i) d[i] = -kSweepBeamRange + 2 * kSweepBeamRange * unit(random);
        predicted.push_back(y0 + J * d);
    }
    ASSERT_EQ(e.workspacePoints.size(), predicted.size());
    const double scale = sv[0] * kSweepBeamRange;  // the largest tip motion, mm
    for (size_t k = 0; k < predicted.size(); ++k)
        EXPECT_LT((e.workspacePoints[k] - predicted[k]).norm(), 1e-3 * scale) << "workspace sample " << k;
    const mesh::ConvexHull hull = mesh::calcConvexHull(predicted);
    ASSERT_FALSE(hull.degenerate);
    // A volume is cubic in the points: relative error <= 3 x theirs (1e-3).
    EXPECT_NEAR(metric(sweep, e, "workspace_volume"), hull.volume, 3e-3 * hull.volume);
    for (int r = 0; r < 3; ++r) {
        double low = INFINITY, high = -INFINITY;
        for (const auto& p : predicted) low = std::min(low, p[r]), high = std::max(high, p[r]);
        EXPECT_NEAR(metric(sweep, e, std::string("extent_") + "xyz"[r]), high - low, 1e-3 * scale) << r;
    }
    EXPECT_EQ(metric(sweep, e, "near_singular_fraction"), 0);
    EXPECT_GT(metric(sweep, e, "max_tension"), 0);

    // Accuracy: e_{k+1} = (1 - mu) e_k from e_0 = |y0 - target|; the count includes the first
    // control sample (k = 0).
    double expectedSamples = 0;
    for (const auto& t : targets) {
        const double e0 = (y0 - t).norm();
        expectedSamples += 1 + std::ceil(std::log(tolerance / e0) / std::log(1 - kSweepBeamMu));
    }
    expectedSamples /= 3;
    EXPECT_EQ(metric(sweep, e, "converged_fraction"), 1);
    EXPECT_NEAR(metric(sweep, e, "samples_to_converge"), expectedSamples, 1e-9);
    EXPECT_LE(metric(sweep, e, "final_error_max"), tolerance);
    EXPECT_EQ(metric(sweep, e, "saturated_samples"), 0);
}

TEST(DesignMetrics, ScenesWithoutWhatTheMetricsNeedAreRejected) {
    const auto dir = freshDirectory("design-metrics-check");
    writeSweepBeamScene(dir);
    auto check = [&](const std::string& attributes, const std::string& body, const std::string& fragment) {
        writeFile(dir / "sweep.xml", sweepXml(attributes, "    <Parameter name=\"via\" values=\"50\"/>\n" + body));
        SweepPlan plan((dir / "sweep.xml").string());
        try {
            plan.validate({0});
            ADD_FAILURE() << fragment;
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    check("", "    <Workspace samples=\"10\"/>\n    <Accuracy controller=\"Beam/nothing\"/>\n", "variant 0 (via=50): <Accuracy>: no controller at 'Beam/nothing'");
    check("solver=\"Beam/nothing\"", "", "variant 0 (via=50): <Sweep>: no ConstraintSolver at solver=\"Beam/nothing\"");
    check("", "    <Parameter name=\"solver\" path=\"Beam.dt\" values=\"0.01\"/>\n    <Set path=\"Beam/constraints.tolerance\" value=\"-1\"/>\n",
          "variant 0 (via=50, solver=0.01): ");
}
