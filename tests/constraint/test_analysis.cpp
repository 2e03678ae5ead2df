// The Jacobian analysis (J = W_ea W_aa^+, Eq. 12-14 of the seed paper) against hand-made matrices
// and on the cable beam (rank, near-singular placements), and the ConstraintMonitor's JSON Lines.
#include "SingularValues.h"
#include "CableBeam.h"

#include "constraint/ConstraintMonitor.h"
#include "constraint/ConstraintSolver.h"
#include "constraint/JacobianAnalysis.h"
#include "constraint/PositionEffector.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>

using namespace soro;
using namespace soro::test;

namespace {

// A random orthogonal n x n matrix (Q of the QR factorization of a random matrix).
Eigen::MatrixXd randomOrthogonal(int n, unsigned seed) {
    std::srand(seed);
    Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
    return Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ() * Eigen::MatrixXd::Identity(n, n);
}

// U S V^T with the given singular values (rows x cols, S rectangular).
Eigen::MatrixXd withSingularValues(int rows, int cols, const Eigen::VectorXd& s, unsigned seed) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(rows, cols);
    for (Eigen::Index i = 0; i < s.size(); ++i) S(i, i) = s[i];
    return randomOrthogonal(rows, seed) * S * randomOrthogonal(cols, seed + 1).transpose();
}

// A random SPD m x m matrix (mm/mN).
Eigen::MatrixXd randomSpd(int m, unsigned seed) {
    std::srand(seed);
    Eigen::MatrixXd B = Eigen::MatrixXd::Random(m, m);
    return B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(m, m);
}

// A run of a cable-beam scene; the tasks stay reachable through the Simulation.
struct BeamRun {
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> simulation;
    std::filesystem::path output;

    BeamRun(const std::string& xml, long samples, const std::string& name) {
        scene = Scene::loadText(xml, name + ".xml");
        simulation = std::make_unique<Simulation>(*scene);
        output = freshDirectory(name);
        RunOptions options;
        options.samples = samples;
        options.outputDirectory = output.string();
        simulation->run(options);
    }
    template <class T>
    T& task(const std::string& path) const {
        auto* t = dynamic_cast<T*>(simulation->findTask(*scene->findComponent(path)));
        if (!t) throw std::runtime_error("no task of the expected type for " + path);
        return *t;
    }
    const ConstraintSpace& space() const { return task<ConstraintSolverTask>("Beam/constraints").getConstraintSpace(); }
};

const std::string kAnalysis = R"(<JacobianAnalysis name="jacobian"/>)";

// Two-sided cables at zero tension: the beam stays at rest.
const std::string kIdle = R"(valueType="force" value="0" minForce="-1e9")";

}  // namespace

// ---- analyzeJacobian on hand-made matrices ----

TEST(JacobianAnalysis, KnownSingularValuesAndJacobian) {
    // W_ea (3 x 4) = U S V^T with singular values 2, 0.5, 1e-3 mm/mN; W_aa SPD.
    const Eigen::Vector3d s(2.0, 0.5, 1e-3);
    const Eigen::MatrixXd Wea = withSingularValues(3, 4, s, 7), Waa = randomSpd(4, 11);
    JacobianReport r = analyzeJacobian(Wea, Waa);
    ASSERT_EQ(r.Wea.singularValues.size(), 3);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.Wea.singularValues[i], s[i], 1e-14) << i;
    EXPECT_EQ(r.Wea.rank, 3);
    EXPECT_NEAR(r.Wea.condition, 2000.0, 1e-8);
    EXPECT_EQ(r.effectorRows, 3);
    EXPECT_EQ(r.actuators, 4);

    // J against an independent solve: J^T = W_aa^-T W_ea^T (LU).
    Eigen::MatrixXd J = Waa.transpose().partialPivLu().solve(Wea.transpose()).transpose();
    EXPECT_LT((r.J - J).norm(), 1e-12 * J.norm());
    // J's singular values and condition against the eigenvalues of J J^T.
    Eigen::VectorXd sJ = singularValuesFromEigen(J);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.Jac.singularValues[i], sJ[i], 1e-9 * sJ[0]) << i;
    EXPECT_NEAR(r.Jac.condition, sJ[0] / sJ[2], 1e-6 * sJ[0] / sJ[2]);
    EXPECT_EQ(r.Jac.rank, 3);
    // W_aa is SPD: full rank, condition = ratio of its extreme eigenvalues.
    Eigen::VectorXd eAA = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Waa).eigenvalues();
    EXPECT_EQ(r.Waa.rank, 4);
    EXPECT_NEAR(r.Waa.condition, eAA[3] / eAA[0], 1e-9 * eAA[3] / eAA[0]);
}

TEST(JacobianAnalysis, SquareCase) {
    // n = 3 (Sec. II.B): W_ea invertible, J invertible with J = W_ea W_aa^-1.
    const Eigen::Vector3d s(1.0, 0.3, 0.1);
    const Eigen::MatrixXd Wea = withSingularValues(3, 3, s, 3), Waa = randomSpd(3, 5);
    JacobianReport r = analyzeJacobian(Wea, Waa);
    EXPECT_NEAR(r.Wea.condition, 10.0, 1e-12);
    EXPECT_LT((r.J * Waa - Wea).norm(), 1e-13 * Wea.norm());
    EXPECT_NEAR(std::abs(r.J.determinant()), std::abs(Wea.determinant() / Waa.determinant()), 1e-12);
}

TEST(JacobianAnalysis, RankDeficient) {
    // A zero singular value in the construction: rank 2 of 3, the smallest at round-off.
    JacobianReport r = analyzeJacobian(withSingularValues(3, 3, Eigen::Vector3d(3.0, 1.0, 0.0), 13), randomSpd(3, 17));
    EXPECT_EQ(r.Wea.rank, 2);
    EXPECT_LT(r.Wea.smallest(), 1e-14);
    EXPECT_GT(r.Wea.condition, 1e14);
    EXPECT_EQ(r.Jac.rank, 2);  // rank(J) = rank(W_ea) with W_aa invertible (Eq. 14)
    EXPECT_EQ(r.Waa.rank, 3);

    // An exactly zero singular value: infinite condition number.
    Eigen::MatrixXd Wea = Eigen::MatrixXd::Zero(3, 2);
    Wea(0, 0) = 1.0;
    r = analyzeJacobian(Wea, Eigen::MatrixXd::Identity(2, 2));
    EXPECT_EQ(r.Wea.rank, 1);
    EXPECT_EQ(r.Wea.smallest(), 0.0);
    EXPECT_TRUE(std::isinf(r.Wea.condition));

    // The tolerance is relative to the largest singular value.
    Eigen::MatrixXd small = withSingularValues(3, 2, Eigen::Vector2d(1.0, 1e-10), 19);
    EXPECT_EQ(analyzeJacobian(small, Eigen::MatrixXd::Identity(2, 2)).Wea.rank, 1);
    EXPECT_EQ(analyzeJacobian(small, Eigen::MatrixXd::Identity(2, 2), 1e-11).Wea.rank, 2);
    EXPECT_EQ(analyzeJacobian(1e-12 * small, Eigen::MatrixXd::Identity(2, 2), 1e-11).Wea.rank, 2);
}

TEST(JacobianAnalysis, SingularWaaUsesThePseudoInverse) {
    // Two identical actuators: W_aa = [[1 1] [1 1]] (rank 1), W_aa^+ = W_aa / 4.
    Eigen::MatrixXd Waa = Eigen::MatrixXd::Ones(2, 2), Wea(3, 2);
    Wea << 1, 1, 2, 2, 0, 0;
    JacobianReport r = analyzeJacobian(Wea, Waa);
    EXPECT_EQ(r.Waa.rank, 1);
    EXPECT_LT((r.J - Wea * Waa / 4.0).norm(), 1e-14);
    EXPECT_TRUE(r.J.allFinite());
}

TEST(JacobianAnalysis, RejectsMismatchedSizes) {
    EXPECT_THROW(analyzeJacobian(Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Identity(3, 3)), std::invalid_argument);
    EXPECT_THROW(analyzeJacobian(Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Ones(2, 3)), std::invalid_argument);
    EXPECT_THROW(analyzeJacobian(Eigen::MatrixXd::Ones(3, 2), Eigen::MatrixXd::Identity(2, 2), -1), std::invalid_argument);
}

// ---- JacobianAnalysis on the cable beam ----

TEST(JacobianAnalysis, TwoCablesGiveRankTwo) {
    // 2 cables, 3 effector rows: rank(W_ea) = 2, the paper's n < 3 case; not near-singular.
    BeamRun run(cableBeam("small", kIdle, kIdle, "<StaticSolver/>", kAnalysis), 3, "jacobian-two");
    const auto& task = run.task<JacobianAnalysisTask>("Beam/jacobian");
    const JacobianSample& last = task.getLast();
    EXPECT_EQ(last.sample, 3);
    EXPECT_EQ(task.getStatistics().samples, 4);  // k = 0..3
    EXPECT_EQ(last.report.Wea.rank, 2);
    EXPECT_EQ(last.report.Jac.rank, 2);
    EXPECT_EQ(last.report.Waa.rank, 2);
    EXPECT_EQ(task.getNearSingularCount(), 0);
    EXPECT_FALSE(last.nearSingular);
    // J is the solver's W_ea W_aa^-1 of the same sample.
    const ConstraintSpace& space = run.space();
    Eigen::MatrixXd J = space.Waa.transpose().partialPivLu().solve(space.Wea.transpose()).transpose();
    EXPECT_LT((last.report.J - J).norm(), 1e-12 * J.norm());
    std::printf("two cables: singular values of W_ea %.6g %.6g mm/mN, cond(W_aa) %.4g, cond(J) %.4g\n",
                last.report.Wea.singularValues[0], last.report.Wea.singularValues[1], last.report.Waa.condition, last.report.Jac.condition);
}

TEST(JacobianAnalysis, FourCablesGiveRankThree) {
    // Cables along the top, both sides and the bottom: rank(W_ea) = 3 at rest.
    std::vector<BeamCable> cables = {{"North", "north", "50 5 9  99 5 9", "-10 5 9", kIdle},
                                     {"East", "east", "50 9 5  99 9 5", "-10 9 5", kIdle},
                                     {"South", "south", "50 5 1  99 5 1", "-10 5 1", kIdle},
                                     {"West", "west", "50 1 5  99 1 5", "-10 1 5", kIdle}};
    BeamRun run(cableBeamScene("small", cables, "<StaticSolver/>", kAnalysis), 1, "jacobian-four");
    const auto& task = run.task<JacobianAnalysisTask>("Beam/jacobian");
    const JacobianReport& r = task.getLast().report;
    EXPECT_EQ(r.Wea.rank, 3);
    EXPECT_EQ(r.Waa.rank, 4);
    EXPECT_EQ(task.getNearSingularCount(), 0);
    std::printf("four cables: singular values of W_ea %.6g %.6g %.6g mm/mN (cond %.4g), cond(W_aa) %.4g\n", r.Wea.singularValues[0],
                r.Wea.singularValues[1], r.Wea.singularValues[2], r.Wea.condition, r.Waa.condition);
}

TEST(JacobianAnalysis, CoplanarCablesAreSingular) {
    // A bad placement with three cables (the paper's n = 3 case, where W_ea should be invertible):
    // all three run parallel to the axis in the beam's diagonal plane y = z (bottom-west corner
    // side, axis, top-east side), each through x = 50 to an anchor at x = 99. The beam, its clamp,
    // its Kuhn tetrahedra (cut around the (1,1,1) diagonal) and the tip effector are all symmetric
    // under y <-> z, so each cable moves the tip within that plane: rank(W_ea) = 2 of 3. The
    // cables' rows H_a are distinct, so W_aa stays SPD and well conditioned.
    std::vector<BeamCable> cables = {{"Low", "low", "50 2 2  99 2 2", "-10 2 2", kIdle},
                                     {"Mid", "mid", "50 5 5  99 5 5", "-10 5 5", kIdle},
                                     {"High", "high", "50 8 8  99 8 8", "-10 8 8", kIdle}};
    testing::internal::CaptureStderr();
    std::unique_ptr<BeamRun> run;
    ASSERT_NO_THROW(run = std::make_unique<BeamRun>(cableBeamScene("small", cables, "<StaticSolver/>", kAnalysis), 3, "jacobian-bad"));
    std::string err = testing::internal::GetCapturedStderr();
    const auto& task = run->task<JacobianAnalysisTask>("Beam/jacobian");
    const JacobianReport& r = task.getLast().report;
    std::printf("coplanar cables: singular values of W_ea %.6g %.6g %.3g mm/mN, cond(W_aa) %.4g\nstderr:\n%s", r.Wea.singularValues[0],
                r.Wea.singularValues[1], r.Wea.singularValues[2], r.Waa.condition, err.c_str());
    EXPECT_EQ(r.Wea.rank, 2);
    EXPECT_LT(r.Wea.smallest(), 1e-12);
    EXPECT_EQ(r.Jac.rank, 2);
    EXPECT_EQ(r.Waa.rank, 3);
    EXPECT_LT(r.Waa.condition, 1e3);
    EXPECT_TRUE(task.getLast().nearSingular);
    EXPECT_EQ(task.getNearSingularCount(), 4);  // every sample, k = 0..3
    EXPECT_LT(task.getStatistics().minSingularValue, 1e-12);
    // Warned once, with component, sample and time; then the summary.
    const std::string warning = "soro: warning: JacobianAnalysis 'jacobian': near-singular at sample 0 (t = 0 s): smallest singular value of W_ea ";
    const size_t at = err.find(warning);
    ASSERT_NE(at, std::string::npos) << err;
    EXPECT_NE(err.find("mm/mN < threshold 1e-06 (rank 2 of 3)", at), std::string::npos) << err;
    EXPECT_EQ(err.find("near-singular at sample", at + warning.size()), std::string::npos) << err;
    EXPECT_NE(err.find("JacobianAnalysis 'jacobian': 4 samples analysed, 4 near-singular"), std::string::npos) << err;
}

TEST(JacobianAnalysis, ThresholdIsTheScenesChoice) {
    // Two cables along the axis, one anchored at x = 50, the other through x = 50 to x = 99: both
    // mostly compress the beam, so W_ea's columns are close to parallel (singular values 8.7e-3 and
    // 2.5e-4 mm/mN) but not exactly: near-singular for threshold="1e-3", not for the default.
    std::vector<BeamCable> cables = {{"Short", "short", "50 5 5", "-10 5 5", kIdle},
                                     {"Long", "long", "50 5 5  99 5 5", "-10 5 5", kIdle}};
    for (const auto& [threshold, expected] : {std::pair<std::string, long>{"", 0}, {"threshold=\"1e-3\"", 2}}) {
        testing::internal::CaptureStderr();
        BeamRun run(cableBeamScene("small", cables, "<StaticSolver/>", "<JacobianAnalysis name=\"jacobian\" " + threshold + "/>"), 1,
                    "jacobian-threshold");
        testing::internal::GetCapturedStderr();
        const auto& task = run.task<JacobianAnalysisTask>("Beam/jacobian");
        EXPECT_EQ(task.getNearSingularCount(), expected) << threshold;
        EXPECT_NEAR(task.getLast().report.Wea.smallest(), 2.5e-4, 0.1e-4);
    }
}

TEST(JacobianAnalysis, NeedsAConstraintSolver) {
    std::string xml = sceneXml("    <JacobianAnalysis name=\"jacobian\"/>\n");
    try {
        Scene::loadText(xml, "nosolver.xml");
        ADD_FAILURE() << "expected a scene error";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("JacobianAnalysis 'jacobian'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("found no ConstraintSolver"), std::string::npos) << e.what();
    }
}

// ---- ConstraintMonitor ----

TEST(ConstraintMonitor, WritesOneCompleteJsonObjectPerSample) {
    // North pulled to 0.5 mm, east held at 2 mN; a monitor in the solver's node and one in the
    // root linking it, every 2 samples.
    const std::string monitors = R"(<ConstraintMonitor name="monitor"/>)";
    std::string xml = cableBeam("large", "value=\"0.5\"", R"(valueType="force" value="2")", "<StaticSolver/>", monitors);
    const std::string rootMonitor = R"(<ConstraintMonitor name="sparse" solver="@Beam/constraints" filename="sub/sparse.jsonl" every="2"/>)";
    xml.insert(xml.find("\n") + 1, "    " + rootMonitor + "\n");
    const long samples = 5;
    BeamRun run(xml, samples, "monitor");
    const ConstraintSpace& space = run.space();
    const auto& body = dynamic_cast<MechanicalObject&>(*run.scene->findComponent("Beam/dofs"));
    const Eigen::VectorXd& x = body.getState(run.simulation->getState()).x;

    // Every line is a complete JSON object with exactly the documented keys.
    std::ifstream in(run.output / "constraints.jsonl");
    std::string text;
    std::vector<nlohmann::json> lines;
    while (std::getline(in, text)) {
        ASSERT_NO_THROW(lines.push_back(nlohmann::json::parse(text))) << text;
        ASSERT_TRUE(lines.back().is_object());
    }
    ASSERT_EQ(lines.size(), static_cast<size_t>(samples + 1));
    const std::set<std::string> keys = {"sample", "time", "effectors", "actuators", "W_ea", "W_aa", "J", "singular_values_W_ea"};
    for (size_t k = 0; k < lines.size(); ++k) {
        std::set<std::string> found;
        for (const auto& item : lines[k].items()) found.insert(item.key());
        EXPECT_EQ(found, keys) << "line " << k;
        EXPECT_EQ(lines[k]["sample"].get<long>(), static_cast<long>(k));
        EXPECT_DOUBLE_EQ(lines[k]["time"].get<double>(), 0.01 * static_cast<double>(k));
        for (const char* name : {"north", "east"}) {
            const auto& a = lines[k]["actuators"][name];
            ASSERT_TRUE(a.is_object()) << name;
            EXPECT_EQ(a.size(), 4u);
            EXPECT_TRUE(a["delta"].is_number() && a["lambda"].is_number() && a["length"].is_number() && a["saturated"].is_boolean());
        }
    }

    // The last line is the solver's constraint space of the last sample, exactly (numbers round-trip).
    const nlohmann::json& last = lines.back();
    auto expectMatrix = [](const nlohmann::json& j, const Eigen::MatrixXd& A, const char* what) {
        ASSERT_EQ(j.size(), static_cast<size_t>(A.rows())) << what;
        for (Eigen::Index r = 0; r < A.rows(); ++r) {
            ASSERT_EQ(j[r].size(), static_cast<size_t>(A.cols())) << what;
            for (Eigen::Index c = 0; c < A.cols(); ++c) EXPECT_EQ(j[r][c].get<double>(), A(r, c)) << what << "(" << r << "," << c << ")";
        }
    };
    expectMatrix(last["W_ea"], space.Wea, "W_ea");
    expectMatrix(last["W_aa"], space.Waa, "W_aa");
    JacobianReport report = analyzeJacobian(space.Wea, space.Waa);
    expectMatrix(last["J"], report.J, "J");
    ASSERT_EQ(last["singular_values_W_ea"].size(), 2u);
    for (int i = 0; i < 2; ++i) EXPECT_EQ(last["singular_values_W_ea"][i].get<double>(), report.Wea.singularValues[i]);
    const char* names[] = {"north", "east"};
    for (int i = 0; i < 2; ++i) {
        const auto& a = last["actuators"][names[i]];
        EXPECT_EQ(a["delta"].get<double>(), space.deltaA[i]);
        EXPECT_EQ(a["lambda"].get<double>(), space.lambda[i]);
        EXPECT_EQ(a["length"].get<double>(), space.cableLength[i]);
        EXPECT_EQ(a["saturated"].get<bool>(), static_cast<bool>(space.saturated[i]));
    }
    EXPECT_NEAR(last["actuators"]["north"]["delta"].get<double>(), 0.5, 1e-3);
    EXPECT_EQ(last["actuators"]["east"]["lambda"].get<double>(), 2.0);
    // The effector: its measured point position, which is also its delta_e.
    const auto& tip = last["effectors"]["tip"];
    ASSERT_EQ(tip.size(), 3u);
    const Vec3 p = space.effectors[0]->calcPositions(x)[0];
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(tip[a].get<double>(), p[a]);
        EXPECT_NEAR(tip[a].get<double>(), space.deltaE[a], 1e-12);
    }

    // every="2" in a sub-directory: samples 0, 2, 4.
    std::ifstream sparse(run.output / "sub" / "sparse.jsonl");
    std::vector<long> written;
    while (std::getline(sparse, text)) written.push_back(nlohmann::json::parse(text)["sample"].get<long>());
    EXPECT_EQ(written, (std::vector<long>{0, 2, 4}));
}

TEST(ConstraintMonitor, EffectorWithSeveralPointsWritesAList) {
    std::string xml = cableBeam("small", kIdle, kIdle, "<StaticSolver/>", R"(<ConstraintMonitor name="monitor"/>)");
    const std::string tip = R"(position="100 5 5")";
    xml.replace(xml.find(tip), tip.size(), R"(position="100 5 5  100 5 9")");
    xml.replace(xml.find(R"(effectorGoal="100 5 20")"), 23, R"(effectorGoal="100 5 20  100 5 24")");
    BeamRun run(xml, 1, "monitor-points");
    std::ifstream in(run.output / "constraints.jsonl");
    std::string text, lastLine;
    while (std::getline(in, text)) lastLine = text;
    nlohmann::json line = nlohmann::json::parse(lastLine);
    const auto& points = line["effectors"]["tip"];
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[1].size(), 3u);
    EXPECT_NEAR(points[1][2].get<double>(), 9.0, 1e-9);  // at rest
    EXPECT_EQ(line["W_ea"].size(), 6u);                   // 3 rows per point
}
