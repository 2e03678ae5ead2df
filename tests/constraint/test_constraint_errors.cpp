// The catalogue of bad constraint scenes (cables, effectors, mappings, the constraint solver) on
// the cable beam of CableBeam.h: each stops the load with a message naming the file, the line and
// the column of the offending element or attribute, the component and the attribute. Expected
// positions are found in the test's own XML text (1 + offset of the token on its line),
// independently of the reader. Then a zero-length segment at run time, and H and the geometric
// stiffness of a mapped cable with a via point against central differences of its length L(x)
// on the body's node positions.
#include "CableBeam.h"

#include "constraint/CableConstraint.h"
#include "softbody/MechanicalObject.h"

#include <algorithm>
#include <functional>
#include <random>

using namespace soro;
using namespace soro::test;

namespace {

const std::string kFile = "cables-bad.xml";

struct Position {
    int line = 0, column = 0;
};

// Where `token` first occurs at or after the first occurrence of `anchor` in `xml` (1-based).
Position locate(const std::string& xml, const std::string& anchor, const std::string& token) {
    const size_t from = xml.find(anchor);
    EXPECT_NE(from, std::string::npos) << "anchor not in the scene: " << anchor;
    const size_t at = xml.find(token, from == std::string::npos ? 0 : from);
    EXPECT_NE(at, std::string::npos) << "token not in the scene: " << token;
    if (from == std::string::npos || at == std::string::npos) return {};
    const size_t lineStart = xml.rfind('\n', at);
    const int column = static_cast<int>(lineStart == std::string::npos ? at + 1 : at - lineStart);
    return {1 + static_cast<int>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(at), '\n')), column};
}

// `xml` with `from` (which must occur) replaced by `to` at its first occurrence.
std::string replaced(std::string xml, const std::string& from, const std::string& to) {
    const size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << "not in the scene: " << from;
    if (at != std::string::npos) xml.replace(at, from.size(), to);
    return xml;
}

// Loads `xml` as kFile and expects its first diagnostic at `where`, its text containing every
// fragment, printed as "cables-bad.xml:line:col: error: ...".
void expectError(const std::string& xml, Position where, const std::vector<std::string>& fragments) {
    try {
        Scene::loadText(xml, kFile);
        ADD_FAILURE() << "expected a scene error containing: " << fragments.front();
    } catch (const SceneError& e) {
        ASSERT_FALSE(e.diagnostics().empty());
        const Diagnostic& d = e.diagnostics().front();
        EXPECT_EQ(d.location.file, kFile) << e.what();
        EXPECT_EQ(d.location.line, where.line) << e.what();
        EXPECT_EQ(d.location.column, where.column) << e.what();
        const std::string prefix = kFile + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) + ": error: ";
        EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
        for (const std::string& f : fragments) EXPECT_NE(d.message.find(f), std::string::npos) << "message: " << d.message << "\nexpected: " << f;
    }
}

// The beam with one cable 'north' in node North (points from the pulled end, then attributes).
std::string oneCable(const std::string& points, const std::string& pullPoint, const std::string& attributes = "") {
    return cableBeamScene("small", {{"North", "north", points, pullPoint, attributes}});
}

const std::string kPoints = "50 5 9  99 5 9";  // a via point and the anchor on the top face (z = 10)
const std::string kPull = "-10 5 9";
const std::string kCable = "<CableConstraint name=\"north\"";
const std::string kEffector = "<PositionEffector name=\"tip\"";

}  // namespace

// ---- BarycentricMapping ----

TEST(ConstraintErrors, AttachmentPointTooFarFromTheMesh) {
    // The anchor 20 mm above the top face (z = 10): beyond the default maxDistance (5 mm), the
    // error is at the mapping; with maxDistance given, at that attribute.
    std::string xml = oneCable("50 5 9  99 5 30", kPull);
    expectError(xml, locate(xml, "name=\"North\"", "<BarycentricMapping"),
                {"BarycentricMapping 'BarycentricMapping': attribute 'maxDistance': ", "MechanicalObject 'points'",
                 "point 1 (99 5 30) is 20 mm from the mesh (maxDistance 5 mm)"});
    xml = replaced(oneCable("50 5 9  99 5 13", kPull), "<BarycentricMapping/>", "<BarycentricMapping maxDistance=\"2\"/>");
    expectError(xml, locate(xml, "name=\"North\"", "maxDistance="),
                {"BarycentricMapping 'BarycentricMapping': attribute 'maxDistance': ", "point 1 (99 5 13) is 3 mm from the mesh (maxDistance 2 mm)"});
    // 3 mm away within the default 5 mm: extrapolated, the scene loads.
    EXPECT_NO_THROW(Scene::loadText(oneCable("50 5 9  99 5 13", kPull), kFile));
}

// ---- CableConstraint: geometry ----

TEST(ConstraintErrors, PullPointOnTheAttachmentPoint) {
    std::string xml = oneCable(kPoints, "50 5 9");
    expectError(xml, locate(xml, kCable, "pullPoint="),
                {"CableConstraint 'north': attribute 'pullPoint': zero-length cable segment at rest: the pull point coincides with "
                 "point 0 of MechanicalObject 'points' (at 50 5 9 mm)"});
}

TEST(ConstraintErrors, ZeroLengthSegmentBetweenTwoCablePoints) {
    std::string xml = oneCable("50 5 9  50 5 9  99 5 9", kPull);
    expectError(xml, locate(xml, kCable, kCable),
                {"CableConstraint 'north': attribute 'indices': zero-length cable segment at rest: points 0 and 1 of MechanicalObject "
                 "'points' coincide (at 50 5 9 mm)"});
    // Through indices: the message names the points of the MechanicalObject, not of the cable.
    xml = oneCable("99 5 9  50 5 9", kPull, "indices=\"1 1 0\"");
    expectError(xml, locate(xml, kCable, "indices="),
                {"CableConstraint 'north': attribute 'indices': zero-length cable segment at rest: points 1 and 1 of MechanicalObject "
                 "'points' coincide (at 50 5 9 mm)"});
}

TEST(ConstraintErrors, CableIndicesOutOfRange) {
    std::string xml = oneCable(kPoints, kPull, "indices=\"0 2\"");
    expectError(xml, locate(xml, kCable, "indices="),
                {"CableConstraint 'north': attribute 'indices': index 2 is out of range (MechanicalObject 'points' has 2 points)"});
    xml = oneCable(kPoints, kPull, "indices=\"0 -1\"");
    expectError(xml, locate(xml, kCable, "indices="), {"CableConstraint 'north': attribute 'indices': expected indices >= 0, got -1"});
}

TEST(ConstraintErrors, CableWithoutPoints) {
    // An empty point set is refused by its MechanicalObject (so a cable, whose indices default to
    // all its node's points, always has one); a node without one by the cable.
    std::string xml = oneCable("", kPull);
    expectError(xml, locate(xml, "name=\"North\"", "<MechanicalObject"), {"MechanicalObject 'points': has no nodes"});
    xml = replaced(replaced(oneCable(kPoints, kPull), "            <BarycentricMapping/>\n", ""),
                   "            <MechanicalObject name=\"points\" position=\"" + kPoints + "\"/>\n", "");
    expectError(xml, locate(xml, kCable, kCable), {"CableConstraint 'north': needs a MechanicalObject in its node (/Beam/North)"});
}

// ---- CableConstraint: pull point ----

TEST(ConstraintErrors, WithoutPullPointACableNeedsTwoPoints) {
    std::string xml = replaced(oneCable("99 5 9", kPull, "hasPullPoint=\"false\""), " pullPoint=\"-10 5 9\"", "");
    expectError(xml, locate(xml, kCable, "hasPullPoint="),
                {"CableConstraint 'north': attribute 'hasPullPoint': without a pull point a cable needs at least two points, got 1"});
}

TEST(ConstraintErrors, MissingOrUnexpectedPullPoint) {
    std::string xml = replaced(oneCable(kPoints, kPull), " pullPoint=\"-10 5 9\"", "");
    expectError(xml, locate(xml, kCable, kCable), {"CableConstraint 'north': ", "missing pullPoint (or set hasPullPoint=\"false\")"});
    xml = oneCable(kPoints, kPull, "hasPullPoint=\"false\"");
    expectError(xml, locate(xml, kCable, "pullPoint="),
                {"CableConstraint 'north': attribute 'pullPoint': a pullPoint is given but hasPullPoint is false"});
}

// ---- CableConstraint: limits ----

TEST(ConstraintErrors, MinForceAboveMaxForce) {
    std::string xml = oneCable(kPoints, kPull, "minForce=\"5\" maxForce=\"1\"");
    expectError(xml, locate(xml, kCable, "maxForce="),
                {"CableConstraint 'north': attribute 'maxForce': contradictory limits: minForce (5) > maxForce (1)"});
    // maxForce below the default minForce (0) is the same contradiction.
    xml = oneCable(kPoints, kPull, "maxForce=\"-1\"");
    expectError(xml, locate(xml, kCable, "maxForce="), {"contradictory limits: minForce (0) > maxForce (-1)"});
}

TEST(ConstraintErrors, DisplacementLimitsMustNotBeNegative) {
    // delta_a = 0 (the rest length) must lie within [-maxNegativeDisp, maxPositiveDisp].
    for (const std::string& attribute : {"maxPositiveDisp", "maxNegativeDisp", "maxDispVariation"}) {
        std::string xml = oneCable(kPoints, kPull, attribute + "=\"-1\"");
        expectError(xml, locate(xml, kCable, attribute + "="),
                    {"CableConstraint 'north': attribute '" + attribute + "': expected a value >= 0, got -1"});
    }
}

// ---- PositionEffector ----

TEST(ConstraintErrors, EffectorIndicesOutOfRange) {
    std::string xml = replaced(cableBeamScene("small", {}), kEffector, kEffector + " indices=\"1\"");
    expectError(xml, locate(xml, kEffector, "indices="),
                {"PositionEffector 'tip': attribute 'indices': index 1 is out of range (MechanicalObject 'points' has 1 point)"});
}

TEST(ConstraintErrors, EffectorWithoutGoal) {
    std::string xml = replaced(cableBeamScene("small", {}), " effectorGoal=\"100 5 20\"", "");
    expectError(xml, locate(xml, kEffector, kEffector), {"PositionEffector 'tip': missing required attribute 'effectorGoal'"});
}

TEST(ConstraintErrors, EffectorGoalCountMismatch) {
    std::string xml = replaced(cableBeamScene("small", {}), "effectorGoal=\"100 5 20\"", "effectorGoal=\"100 5 20  100 5 30\"");
    expectError(xml, locate(xml, kEffector, "effectorGoal="),
                {"PositionEffector 'tip': attribute 'effectorGoal': expected one goal per effector point (1), got 2"});
}

// ---- ConstraintSolver ----

TEST(ConstraintErrors, ConstraintSolverWithoutSoftBodySolver) {
    std::string xml = cableBeamScene("small", {{"North", "north", kPoints, kPull, ""}}, "");
    expectError(xml, locate(xml, "<ConstraintSolver", "<ConstraintSolver"),
                {"ConstraintSolver 'constraints': needs a StaticSolver or EulerImplicitSolver in its node (/Beam)"});
}

TEST(ConstraintErrors, CableOrEffectorWithoutConstraintSolver) {
    // Without a ConstraintSolver nothing would act on them: a load error, not a silent no-op.
    const std::string solver = "<ConstraintSolver name=\"constraints\"/>";
    std::string xml = replaced(oneCable(kPoints, kPull), solver, "");
    expectError(xml, locate(xml, kCable, kCable),
                {"CableConstraint 'north': no ConstraintSolver in its node or above (/Beam/North)"});
    xml = replaced(cableBeamScene("small", {}), solver, "");
    expectError(xml, locate(xml, kEffector, kEffector), {"PositionEffector 'tip': no ConstraintSolver in its node or above (/Beam/Tip)"});
}

TEST(ConstraintErrors, CableUnderTwoConstraintSolvers) {
    // Both would drive the body and act on the cable.
    std::string xml = cableBeamScene("small", {{"North", "north", kPoints, kPull, ""}}, "<StaticSolver/>",
                                     "<ConstraintSolver name=\"second\"/>");
    expectError(xml, locate(xml, kCable, kCable),
                {"CableConstraint 'north': ", "ConstraintSolver 'constraints'", "ConstraintSolver 'second'"});
}

// ---- Runtime ----

TEST(ConstraintErrors, ZeroLengthSegmentAtRunTimeNamesTheCable) {
    // Every node at the origin: all mapped points coincide.
    auto scene = Scene::loadText(oneCable(kPoints, kPull), kFile);
    const auto& cable = dynamic_cast<const CableBase&>(*scene->findComponent("Beam/North/north"));
    const Eigen::VectorXd x = Eigen::VectorXd::Zero(3 * cable.getPoints().getBody().getNodeCount());
    Eigen::MatrixXd row = Eigen::MatrixXd::Zero(1, x.size());
    for (const auto& call : std::vector<std::function<void()>>{[&] { cable.calcLength(x); }, [&] { cable.addRow(x, row); }}) {
        try {
            call();
            ADD_FAILURE() << "expected an error";
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find("CableConstraint 'north': zero-length cable segment: points 0 and 1 of MechanicalObject "
                                                 "'points' coincide (at 0 0 0 mm)"),
                      std::string::npos)
                << e.what();
        }
    }
}

// ---- H against finite differences ----

TEST(ConstraintErrors, CableRowThroughTheMappingIsMinusTheLengthGradient) {
    // A cable bent at a via point: pulled from (-10 5 9) through (50 5 9) to (99 5 1), embedded in
    // the beam by a BarycentricMapping. Rest length by hand, then H = -dL/dx on the body's nodes
    // against central differences of calcLength at a perturbed configuration (0.5 mm noise).
    auto scene = Scene::loadText(oneCable("50 5 9  99 5 1", kPull), "cable-row.xml");
    const auto& cable = dynamic_cast<const CableBase&>(*scene->findComponent("Beam/North/north"));
    ASSERT_NE(cable.getPoints().getMapping(), nullptr);
    EXPECT_NEAR(cable.getRestLength(), 60 + std::sqrt(49.0 * 49 + 8 * 8), 1e-12);

    const MechanicalObject& body = cable.getPoints().getBody();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> noise(-0.5, 0.5);
    const Eigen::VectorXd& rest = body.getRestPositions();
    EXPECT_NEAR(cable.calcLength(rest), cable.getRestLength(), 1e-12);
    Eigen::VectorXd x(rest.size());
    for (Eigen::Index j = 0; j < x.size(); ++j) x[j] = rest[j] + noise(rng);

    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, x.size());
    cable.addRow(x, H);
    Eigen::RowVectorXd fd(x.size());
    const double h = 1e-4;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
        Eigen::VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        fd[j] = -(cable.calcLength(xp) - cable.calcLength(xm)) / (2 * h);
    }
    const double relativeError = (H.row(0) - fd).norm() / H.norm();
    EXPECT_LE(relativeError, 1e-6) << "H  " << H << "\nFD " << fd;
    // The via point contributes: H is nonzero on nodes near x = 50 (its tetrahedron's nodes).
    double nearVia = 0;
    for (int i = 0; i < body.getNodeCount(); ++i)
        if (std::abs(rest[3 * i] - 50) <= 10) nearVia += H.block<1, 3>(0, 3 * i).norm();
    EXPECT_GT(nearVia, 0.1);
}

TEST(ConstraintErrors, CableGeometricStiffnessThroughTheMappingIsTheLengthHessian) {
    // The same cable: J^T G J at a tension of 2 mN against 2 x central differences of -H, i.e. of
    // d2L/dx2 on the body's nodes (the quasi-static Newton of the ConstraintSolver uses it).
    auto scene = Scene::loadText(oneCable("50 5 9  99 5 1", kPull), "cable-hessian.xml");
    const auto& cable = dynamic_cast<const CableBase&>(*scene->findComponent("Beam/North/north"));
    const Eigen::VectorXd& rest = cable.getPoints().getBody().getRestPositions();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> noise(-0.5, 0.5);
    Eigen::VectorXd x(rest.size());
    for (Eigen::Index j = 0; j < x.size(); ++j) x[j] = rest[j] + noise(rng);

    const double tension = 2;
    const Eigen::Index k = 3 * cable.getCablePointCount();
    Eigen::MatrixXd J(k, x.size()), G(k, k);
    cable.calcGeometricStiffness(x, tension, J, G);
    const Eigen::MatrixXd K = J.transpose() * G * J;
    Eigen::MatrixXd fd(x.size(), x.size());
    const double h = 1e-4;
    for (Eigen::Index j = 0; j < x.size(); ++j) {
        Eigen::VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        Eigen::MatrixXd Hp = Eigen::MatrixXd::Zero(1, x.size()), Hm = Hp;
        cable.addRow(xp, Hp);
        cable.addRow(xm, Hm);
        fd.col(j) = -tension * (Hp - Hm).transpose() / (2 * h);
    }
    EXPECT_GT(K.norm(), 0);
    EXPECT_LE((K - fd).norm(), 1e-6 * K.norm());
}

// ---- ConstraintSolver: stabilityCheck ----

TEST(ConstraintErrors, StabilityCheckWithADynamicSolver) {
    // The check is of quasi-static equilibria: set with an EulerImplicitSolver, it is an error at
    // the attribute.
    std::string xml = cableBeamScene("small", {{"North", "north", kPoints, kPull, ""}}, R"(<EulerImplicitSolver name="solver"/>)");
    xml = replaced(xml, R"(<ConstraintSolver name="constraints"/>)", R"(<ConstraintSolver name="constraints" stabilityCheck="every"/>)");
    expectError(xml, locate(xml, "<ConstraintSolver", "stabilityCheck="),
                {"ConstraintSolver 'constraints': attribute 'stabilityCheck': checks quasi-static equilibria: has no effect with "
                 "EulerImplicitSolver 'solver'"});
}
