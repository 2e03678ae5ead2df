// The soro Diamond robot (scenes/diamond, docs/diamond.md): the shipped direct-actuation scene
// pulls the north cable 20 mm (the top moves north and down, the held cables keep their lengths,
// Eq. 7 agrees with the motion), the rank of W_ea for good and bad cable placements (Eq. 13-14),
// and the same set-up on the SoftRobots mesh when that reference data is present.
// Units: mm, kg, s, mN.
#include "SingularValues.h"
#include "../core/SceneTestUtil.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "solver/Simulation.h"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

using namespace soro;
using namespace soro::test;

namespace {

const std::string kDirect = "diamond/diamond_direct.xml";

// The effector of diamond_effector.xml: the top point on the axis, inside the hub.
const std::string kEffector = R"(        <Node name="Effector">
            <MechanicalObject name="points" position="0 0 125"/>
            <PositionEffector name="top" effectorGoal="0 0 125"/>
            <BarycentricMapping/>
        </Node>
)";

// The end of the Diamond node and of the root in the shipped scenes.
const std::string kClose = "    </Node>\n</Node>";

// diamond_direct.xml as shipped, with the effector added at the end of the Diamond node.
std::string directWithEffector() {
    std::string xml = readFile(scenePath(kDirect));
    const size_t at = xml.rfind(kClose);
    if (at == std::string::npos) throw std::runtime_error(kDirect + ": no '" + kClose + "' at its end");
    return xml.insert(at, kEffector);
}

// One cable of a variant: node name, CableConstraint name, attachment point, pull point.
struct Cable {
    std::string node, name, attachment, pullPoint;
};

// diamond_direct.xml's robot (mesh, material, clamp, solvers: everything before its first cable
// node) with other cables, all two-sided and held at their rest lengths, the effector, and `extra`.
std::string variant(const std::vector<Cable>& cables, const std::string& extra) {
    const std::string shipped = readFile(scenePath(kDirect));
    const size_t cut = shipped.find("        <Node name=\"North\">");
    if (cut == std::string::npos) throw std::runtime_error(kDirect + ": no North cable node");
    std::string xml = shipped.substr(0, cut) + "        " + extra + "\n";
    for (const Cable& c : cables)
        xml += "        <Node name=\"" + c.node + "\">\n            <MechanicalObject name=\"points\" position=\"" + c.attachment +
               "\"/>\n            <CableConstraint name=\"" + c.name + "\" pullPoint=\"" + c.pullPoint +
               "\" value=\"0\" minForce=\"-1e9\"/>\n            <BarycentricMapping/>\n        </Node>\n";
    return xml + kEffector + kClose + "\n";
}

// A run that keeps the ConstraintSpace of every sample (k = 0, 1, ...).
struct DiamondRun {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> simulation;
    std::vector<ConstraintSpace> samples;
    double seconds = 0;

    DiamondRun(std::unique_ptr<Scene> built, long count, const std::string& name, const std::string& solverPath = "Diamond/constraints")
        : scene(std::move(built)) {
        simulation = std::make_unique<Simulation>(*scene);
        const Component& solver = *scene->findComponent(solverPath);
        RunOptions options;
        options.samples = count;
        options.outputDirectory = freshDirectory(name).string();
        options.progress = [&](const SampleInfo&, long) {
            samples.push_back(dynamic_cast<const ConstraintSolverTask&>(*simulation->findTask(solver)).getConstraintSpace());
        };
        const auto start = std::chrono::steady_clock::now();
        simulation->run(options);
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    template <class T>
    const T& task(const std::string& path) const {
        return dynamic_cast<const T&>(*simulation->findTask(*scene->findComponent(path)));
    }
};

// The rest state (sample 0) of a variant, with a JacobianAnalysis of the given threshold; its
// warnings on stderr are returned in `err`.
std::unique_ptr<DiamondRun> atRest(const std::vector<Cable>& cables, const std::string& name, const std::string& threshold,
                                   std::string& err) {
    testing::internal::CaptureStderr();
    std::unique_ptr<DiamondRun> run;
    try {
        const std::string analysis = "<JacobianAnalysis name=\"jacobian\" threshold=\"" + threshold + "\"/>";
        run = std::make_unique<DiamondRun>(Scene::loadText(variant(cables, analysis), scenePath("diamond/" + name + ".xml")), 0,
                                           "diamond-" + name);
    } catch (...) {
        err = testing::internal::GetCapturedStderr();
        throw;
    }
    err = testing::internal::GetCapturedStderr();
    return run;
}

// The cables of diamond_direct.xml: knee centre -> pull point on the base column, 5 mm above its bottom.
const Cable kNorth{"North", "north", "0 90 45", "0 15 -35"};
const Cable kWest{"West", "west", "-90 0 45", "-15 0 -35"};
const Cable kSouth{"South", "south", "0 -90 45", "0 -15 -35"};
const Cable kEast{"East", "east", "90 0 45", "15 0 -35"};

// The weakest-direction threshold of the rank tests, mm/mN (0.1 mm of effector motion per N): the
// robot's W_ea is about 1e-2 mm/mN, and its weakest direction with the four shipped cables about
// 3e-3 mm/mN. The default (1e-6, 1 um per N) is for exact singularities.
const std::string kThreshold = "1e-4";

}  // namespace

// ---- the shipped direct-actuation scene ----

TEST(DiamondDirect, NorthPullMovesTheTopNorthAndDown) {
    // diamond_direct.xml as shipped (north to 20 mm by at most 1 mm per sample, the others held,
    // gravity) with the top effector of diamond_effector.xml: 20 samples are enough, as gravity
    // already shortens the north cable at sample 1.
    DiamondRun run(Scene::loadText(directWithEffector(), scenePath(kDirect)), 20, "diamond-direct");
    const std::vector<ConstraintSpace>& s = run.samples;
    ASSERT_EQ(s.size(), 21u);
    ASSERT_EQ(s[0].actuators.size(), 4u);
    const char* names[] = {"north", "west", "south", "east"};
    for (int i = 0; i < 4; ++i) ASSERT_EQ(s[0].actuators[i]->getName(), names[i]);
    ASSERT_EQ(s[0].deltaE.size(), 3);

    std::printf(" k   delta_N (mm)  lambda N W S E (mN)                 effector - rest (mm)        Newton\n");
    long reached = -1;
    for (size_t k = 0; k < s.size(); ++k) {
        const ConstraintSpace& c = s[k];
        const Eigen::Vector3d e = c.deltaE - s[0].deltaE;
        std::printf("%2zu  %12.7f  %8.1f %8.1f %8.1f %8.1f  (%7.3f, %7.3f, %7.3f)  %4d\n", k, c.deltaA[0], c.lambda[0], c.lambda[1],
                    c.lambda[2], c.lambda[3], e.x(), e.y(), e.z(), c.newtonIterations);
        // The held cables keep their rest lengths at every sample.
        for (int i = 1; i < 4; ++i) EXPECT_LE(std::abs(c.deltaA[i]), 1e-6) << names[i] << " at sample " << k;
        if (k >= 2) {
            // From sample 2 on the north cable is taut and shortened by at most 1 mm per sample.
            EXPECT_GT(c.lambda[0], 0) << k;
            EXPECT_GE(c.deltaA[0], s[k - 1].deltaA[0] - 1e-9) << k;
            EXPECT_LE(c.deltaA[0], s[k - 1].deltaA[0] + 1 + 1e-6) << k;
        }
        if (reached < 0 && std::abs(c.deltaA[0] - 20) <= 1e-6) reached = static_cast<long>(k);
    }
    std::printf("run: %.2f s for %zu samples\n", run.seconds, s.size() - 1);

    // Gravity comes at sample 1: it lowers the knees, shortening the north cable by more than the
    // 1 mm asked for; a cable cannot push, so it is slack (the held cables can, and do).
    EXPECT_EQ(s[1].lambda[0], 0.0);
    EXPECT_GT(s[1].deltaA[0], 1.0);
    // The 20 mm are reached and held.
    ASSERT_GE(reached, 2) << "the north cable never reached 20 mm";
    for (size_t k = reached; k < s.size(); ++k) EXPECT_NEAR(s[k].deltaA[0], 20.0, 1e-6) << k;

    // The top moves north (+y) and down, from rest and by the pull alone (from sample 1).
    const Eigen::Vector3d fromRest = s.back().deltaE - s[0].deltaE, byPull = s.back().deltaE - s[1].deltaE;
    EXPECT_GT(fromRest.y(), 0);
    EXPECT_LT(fromRest.z(), 0);
    EXPECT_GT(byPull.y(), 0);
    EXPECT_LT(byPull.z(), 0);

    // Independent check, Eq. 7 at sample 1: the first-order prediction W_ea(x_1) (lambda_2 -
    // lambda_1) of the next sample's motion (the first 1 mm of pull) has the signs of the motion
    // the Newton solve finds, and its size to first order (the sample is a finite step).
    const Eigen::Vector3d predicted = s[1].Wea * (s[2].lambda - s[1].lambda), measured = s[2].deltaE - s[1].deltaE;
    std::printf("sample 1 -> 2: W_ea dlambda = (%.4f, %.4f, %.4f) mm, measured (%.4f, %.4f, %.4f) mm\n", predicted.x(), predicted.y(),
                predicted.z(), measured.x(), measured.y(), measured.z());
    EXPECT_GT(predicted.y(), 0);
    EXPECT_LT(predicted.z(), 0);
    EXPECT_GT(measured.y(), 0);
    EXPECT_LT(measured.z(), 0);
    EXPECT_LT((predicted - measured).norm(), 0.1 * measured.norm());
    // And the north column of W_ea at rest points the same way.
    EXPECT_GT(s[0].Wea(1, 0), 0);
    EXPECT_LT(s[0].Wea(2, 0), 0);
}

// ---- rank of W_ea at rest (Eq. 13-14) ----

TEST(DiamondJacobian, FourCablesGiveRankThreeAtRest) {
    std::string err;
    auto run = atRest({kNorth, kWest, kSouth, kEast}, "rank-four", kThreshold, err);
    const auto& task = run->task<JacobianAnalysisTask>("Diamond/jacobian");
    const JacobianReport& r = task.getLast().report;
    EXPECT_EQ(task.getLast().sample, 0);
    EXPECT_EQ(r.Wea.rank, 3);
    EXPECT_EQ(r.Waa.rank, 4);
    EXPECT_EQ(task.getNearSingularCount(), 0) << err;
    EXPECT_GT(r.Wea.smallest(), 10 * std::stod(kThreshold));
    // The analysis' singular values against the eigenvalues of W_ea W_ea^T of the solver's W_ea.
    const Eigen::VectorXd reference = singularValuesFromEigen(run->samples.back().Wea);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.Wea.singularValues[i], reference[i], 1e-9 * reference[0]) << i;
    std::printf("four cables: singular values of W_ea %.4g %.4g %.4g mm/mN, cond(W_aa) %.4g\n", r.Wea.singularValues[0],
                r.Wea.singularValues[1], r.Wea.singularValues[2], r.Waa.condition);
}

TEST(DiamondJacobian, TwoCablesGiveRankTwo) {
    // Opposite legs (north + south) and neighbouring legs (north + west): the paper's n < 3 case.
    for (const auto& [name, cables] : {std::pair<std::string, std::vector<Cable>>{"rank-north-south", {kNorth, kSouth}},
                                       {"rank-north-west", {kNorth, kWest}}}) {
        std::string err;
        auto run = atRest(cables, name, kThreshold, err);
        const auto& task = run->task<JacobianAnalysisTask>("Diamond/jacobian");
        const JacobianReport& r = task.getLast().report;
        EXPECT_EQ(r.Wea.singularValues.size(), 2) << name;
        EXPECT_EQ(r.Wea.rank, 2) << name;
        EXPECT_EQ(r.Jac.rank, 2) << name;
        EXPECT_EQ(r.Waa.rank, 2) << name;
        EXPECT_EQ(task.getNearSingularCount(), 0) << name << "\n" << err;
        std::printf("%s: singular values of W_ea %.4g %.4g mm/mN\n", name.c_str(), r.Wea.singularValues[0], r.Wea.singularValues[1]);
    }
}

TEST(DiamondJacobian, AllCablesOnOneLegAreNearSingular) {
    // A deliberately bad placement: four cables spread along the north leg (lower beam, knee, upper
    // beam twice, on the leg's centre lines), pulled from the base's north face. All lie in the
    // leg's mid-plane x = 0, a symmetry plane of the robot, so they move the top in that plane
    // only: W_ea has rank 2 but for the mesh's asymmetry (the mesh is not mirror-symmetric), far
    // below the weakest direction of the four shipped cables. The cables themselves are distinct:
    // W_aa is full rank.
    const std::vector<Cable> cables = {{"Lower", "lower", "0 50 33.89", "0 15 -35"},
                                       {"Knee", "knee", "0 90 45", "0 15 -20"},
                                       {"Upper", "upper", "0 50 77.44", "0 15 0"},
                                       {"High", "high", "0 30 93.67", "0 15 30"}};
    std::string err;
    auto run = atRest(cables, "rank-one-leg", kThreshold, err);
    const auto& task = run->task<JacobianAnalysisTask>("Diamond/jacobian");
    const JacobianReport& r = task.getLast().report;
    std::printf("one leg: singular values of W_ea %.4g %.4g %.3g mm/mN, cond(W_aa) %.4g\nstderr:\n%s", r.Wea.singularValues[0],
                r.Wea.singularValues[1], r.Wea.singularValues[2], r.Waa.condition, err.c_str());
    EXPECT_TRUE(task.getLast().nearSingular);
    EXPECT_EQ(task.getNearSingularCount(), 1);  // the one sample, k = 0
    EXPECT_LT(r.Wea.smallest(), std::stod(kThreshold));
    EXPECT_LT(r.Wea.smallest(), 1e-2 * r.Wea.singularValues[1]);
    EXPECT_EQ(r.Waa.rank, 4);
    EXPECT_NE(err.find("JacobianAnalysis 'jacobian': near-singular at sample 0"), std::string::npos) << err;
}

// ---- the SoftRobots mesh (reference data outside the repository) ----

TEST(DiamondSoftRobotsMesh, PullsNorthWhenTheMeshIsPresent) {
    const std::filesystem::path mesh = std::filesystem::path(SORO_SHARED_DIR) / "data/softrobots-diamond/diamond.vtk";
    if (!std::filesystem::exists(mesh)) GTEST_SKIP() << mesh << " is absent (reference data, not part of soro)";
    DiamondRun run(Scene::loadFile(scenePath("diamond/softrobots_mesh.xml")), 3, "diamond-softrobots");
    const std::vector<ConstraintSpace>& s = run.samples;
    ASSERT_EQ(s.size(), 4u);
    for (size_t k = 1; k < s.size(); ++k) {
        EXPECT_NEAR(s[k].deltaA[0], static_cast<double>(k), 1e-6) << k;  // 1 mm per sample
        EXPECT_GT(s[k].lambda[0], 0) << k;
        for (int i = 1; i < 4; ++i) EXPECT_LE(std::abs(s[k].deltaA[i]), 1e-6) << i << " at sample " << k;
    }
    // On that mesh the cables run from the knees to points high on the base, above the lower legs:
    // the pull draws the knee in and the top goes south (-y) and up, the opposite of soro's Diamond
    // (docs/diamond.md).
    const Eigen::Vector3d byPull = s[3].deltaE - s[1].deltaE;
    std::printf("SoftRobots mesh: top moved (%.3f, %.3f, %.3f) mm from sample 1 to 3, north tension %.1f mN; %.2f s\n", byPull.x(),
                byPull.y(), byPull.z(), s[3].lambda[0], run.seconds);
    EXPECT_LT(byPull.y(), 0);
    EXPECT_GT(byPull.z(), 0);
}
