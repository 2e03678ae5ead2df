// SurfacePressureConstraint: a closed cavity mapped into a soft body, lambda the pressure (kPa),
// delta the volume growth (mm3). Checked against finite differences (its row, its stiffness, the
// compliances W_aa and W_ea), its modes and limits against each other, and its load-time errors.
#include "CableBeam.h"

#include "constraint/ConstraintSolver.h"
#include "constraint/SurfacePressureConstraint.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"
#include "solver/SoftBodySolver.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

using namespace soro;
using namespace soro::test;

namespace {

// An icosahedron of radius r centred at c, normals outwards: "x y z ..." and "a b c ...".
struct Surface {
    std::string points, triangles;
};
Surface icosahedron(const fem::Vec3& c, double r) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    std::vector<fem::Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const int f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    Surface s;
    for (const fem::Vec3& p : v) s.points += formatValue(c + r * p.normalized()) + "  ";
    for (const auto& tri : f) s.triangles += std::to_string(tri[0]) + " " + std::to_string(tri[1]) + " " + std::to_string(tri[2]) + "  ";
    return s;
}

// The volume of the icosahedron of circumradius r: 5/12 (3 + sqrt 5) a^3, edge a = r / sin(2 pi / 5).
double icosahedronVolume(double r) {
    const double a = r / std::sin(2 * M_PI / 5);
    return 5.0 / 12 * (3 + std::sqrt(5.0)) * a * a * a;
}

// The cable beam (CableBeam.h) with a cavity of radius 3 mm at (50, 5, 5) (`attributes` of its
// SurfacePressureConstraint, `triangles` replaceable) and, optionally, the north cable.
std::string cavityBeam(const std::string& method, const std::string& attributes, bool withCable = false,
                       const std::string& triangles = icosahedron(fem::Vec3(50, 5, 5), 3).triangles,
                       const std::string& solver = "<StaticSolver/>") {
    std::vector<BeamCable> cables;
    if (withCable) cables.push_back({"North", "north", "50 5 9  99 5 9", "-10 5 9", R"(valueType="force" minForce="-1e9" value="0")"});
    std::string xml = cableBeamScene(method, cables, solver);
    const std::string cavity = R"(        <Node name="Cavity">
            <MechanicalObject name="points" position=")" + icosahedron(fem::Vec3(50, 5, 5), 3).points + R"("/>
            <SurfacePressureConstraint name="cavity" triangles=")" + triangles + "\" " + attributes + R"(/>
            <BarycentricMapping/>
        </Node>
)";
    xml.insert(xml.find("        <Node name=\"Tip\">"), cavity);
    return xml;
}

using Result = BeamResult;
Result run(const std::string& xml, long samples) { return runBeamScene(xml, samples, "cavity"); }

std::string pressure(double p) { return "valueType=\"pressure\" value=\"" + formatValue(p) + "\""; }

// The row H = dV/dx against central differences of V, and the stiffness -p d2V/dx2 (its blocks,
// assembled densely) against central differences of -p H, at a configuration x near rest.
void checkDerivatives(const Actuator& cavity, const Eigen::VectorXd& x, double p) {
    const Eigen::Index n = x.size();
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, n);
    cavity.addRow(x, H);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    cavity.forEachStiffnessBlock(x, p, [&](int a, int b, const Eigen::Matrix3d& B) { K.block<3, 3>(3 * a, 3 * b) += B; });
    EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm()) << "the stiffness is symmetric";
    const double h = 1e-4;
    double rowError = 0, rowNorm = H.norm(), stiffnessError = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::VectorXd plus = x, minus = x;
        plus[i] += h;
        minus[i] -= h;
        const double dV = (cavity.calcDisplacement(plus) - cavity.calcDisplacement(minus)) / (2 * h);
        rowError = std::max(rowError, std::abs(dV - H(0, i)));
        Eigen::MatrixXd Hp = Eigen::MatrixXd::Zero(1, n), Hm = Eigen::MatrixXd::Zero(1, n);
        cavity.addRow(plus, Hp);
        cavity.addRow(minus, Hm);
        // The stiffness is -d(p H^T)/dx: column i.
        const Eigen::VectorXd column = -p * (Hp - Hm).transpose() / (2 * h);
        stiffnessError = std::max(stiffnessError, (column - K.col(i)).lpNorm<Eigen::Infinity>());
    }
    // V is cubic in x: central differences are exact to O(h^2) times its third derivative (1), and
    // round-off of V / h.
    EXPECT_LT(rowError, 1e-6 * rowNorm) << "dV/dx";
    EXPECT_LT(stiffnessError, 1e-6 * K.lpNorm<Eigen::Infinity>()) << "-p d2V/dx2";
    EXPECT_GT(K.norm(), 0);
}

}  // namespace

TEST(SurfacePressure, RowAndStiffnessMatchFiniteDifferences) {
    auto scene = Scene::loadText(cavityBeam("small", pressure(0)), "cavity.xml");
    const auto* cavity = dynamic_cast<const SurfacePressureConstraint*>(scene->findComponent("Beam/Cavity/cavity"));
    ASSERT_NE(cavity, nullptr);
    const auto* body = dynamic_cast<const MechanicalObject*>(scene->findComponent("Beam/dofs"));
    // The icosahedron's volume: 20 triangles of the circumradius 3 (exact).
    EXPECT_NEAR(cavity->getRestVolume(), icosahedronVolume(3), 1e-9);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> noise(-0.3, 0.3);
    Eigen::VectorXd x = body->getRestPositions();
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += noise(random);
    checkDerivatives(*cavity, x, 2.5);
}

TEST(SurfacePressure, PneuNetCavityDerivativesMatchFiniteDifferences) {
    const std::string data = std::string(SORO_SHARED_DIR) + "/data/softrobots-pneunet/";
    if (!std::filesystem::exists(data + "pneunetCavityCut.stl")) GTEST_SKIP() << "no PneuNet reference data in " << data;
    const std::string xml = R"(<Node name="root" dt="0.01">
    <Node name="Finger">
        <MeshVTKLoader name="loader" filename=")" + data + R"(pneunetCutCoarse.vtk"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <TetrahedronFEMForceField youngModulus="500" poissonRatio="0.3"/>
        <BoxROI name="base" box="-10 0 -20 0 30 20"/>
        <FixedConstraint indices="@base.indices"/>
        <StaticSolver/>
        <ConstraintSolver name="constraints"/>
        <Node name="Cavity">
            <MeshSTLLoader name="loader" filename=")" + data + R"(pneunetCavityCut.stl"/>
            <MechanicalObject name="points" src="@loader"/>
            <SurfacePressureConstraint name="cavity" triangles="@loader.triangles"/>
            <BarycentricMapping/>
        </Node>
    </Node>
</Node>)";
    auto scene = Scene::loadText(xml, "pneunet.xml");
    const auto* cavity = dynamic_cast<const SurfacePressureConstraint*>(scene->findComponent("Finger/Cavity/cavity"));
    ASSERT_NE(cavity, nullptr);
    // The STL's own volume (divergence theorem on its 912 facets, computed outside soro): 8887.5 mm3.
    EXPECT_NEAR(cavity->getRestVolume(), 8887.5, 1e-6);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> noise(-0.2, 0.2);
    Eigen::VectorXd x = dynamic_cast<const MechanicalObject*>(scene->findComponent("Finger/dofs"))->getRestPositions();
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += noise(random);
    checkDerivatives(*cavity, x, 1.5);
}

TEST(SurfacePressure, ComplianceOfCavityAndCableMatchesFiniteDifferences) {
    // A mixed robot: the cavity and a two-sided cable. Column j of W_aa and W_ea: central
    // differences of the measured delta_a and delta_e with respect to actuator j's force (pressure
    // in kPa for the cavity, tension in mN for the cable), at rest with the linear model.
    const double eps = 1e-3;
    auto scene = [&](double p, double f) {
        std::string xml = cavityBeam("small", pressure(p), true);
        xml.replace(xml.find(R"(value="0")"), 9, "value=\"" + formatValue(f) + "\"");
        return xml;
    };
    const Result base = run(scene(0, 0), 1);
    ASSERT_EQ(base.space.Waa.rows(), 2);
    // Actuators in scene order: the cable (node North) then the cavity.
    for (int j = 0; j < 2; ++j) {
        const auto plus = run(scene(j == 1 ? eps : 0, j == 0 ? eps : 0), 1).space;
        const auto minus = run(scene(j == 1 ? -eps : 0, j == 0 ? -eps : 0), 1).space;
        const Eigen::VectorXd dA = (plus.deltaA - minus.deltaA) / (2 * eps), dE = (plus.deltaE - minus.deltaE) / (2 * eps);
        EXPECT_LT((dA - base.space.Waa.col(j)).norm(), 1e-6 * base.space.Waa.col(j).norm()) << "column " << j << "\nFD " << dA.transpose()
                                                                                          << "\nW  " << base.space.Waa.col(j).transpose();
        EXPECT_LT((dE - base.space.Wea.col(j)).norm(), 1e-6 * base.space.Wea.col(j).norm()) << "column " << j;
    }
    EXPECT_LT((base.space.Waa - base.space.Waa.transpose()).norm(), 1e-10 * base.space.Waa.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(base.space.Waa).eigenvalues().minCoeff(), 0);
    EXPECT_GT(base.space.Waa(1, 1), 0) << "pressure inflates the cavity";
}

TEST(SurfacePressure, VolumeGrowthTargetAndPressureAgree) {
    // A volume growth imposed and the pressure that the solve found for it, imposed in turn, give
    // the same equilibrium (corotational, exact tangent: Newton to 1e-8 mm).
    const Result volume = run(cavityBeam("large/energy", R"(valueType="volumeGrowth" value="0.5")"), 1);
    EXPECT_NEAR(volume.space.deltaA[0], 0.5, 1e-6);
    const double p = volume.space.lambda[0];
    EXPECT_GT(p, 0);
    const Result imposed = run(cavityBeam("large/energy", pressure(p)), 1);
    EXPECT_NEAR(imposed.space.deltaA[0], 0.5, 1e-6);
    EXPECT_LT((imposed.x - volume.x).lpNorm<Eigen::Infinity>(), 1e-6);
    // The measured volume is V0 + the growth.
    EXPECT_NEAR(volume.space.cableLength[0], icosahedronVolume(3) + 0.5, 1e-6);
}

TEST(SurfacePressure, PressureLimitSaturatesAVolumeTarget) {
    const Result free = run(cavityBeam("small", R"(valueType="volumeGrowth" value="0.5")"), 1);
    const double needed = free.space.lambda[0];
    const Result held = run(cavityBeam("small", R"(valueType="volumeGrowth" value="0.5" maxPressure=")" + formatValue(needed / 2) + "\""), 1);
    EXPECT_DOUBLE_EQ(held.space.lambda[0], needed / 2);
    EXPECT_TRUE(held.space.saturated[0]);
    EXPECT_LT(held.space.deltaA[0], 0.5);
    EXPECT_FALSE(free.space.saturated[0]);
}

TEST(SurfacePressure, NewtonConvergesQuadraticallyUnderPressure) {
    // The pressure's follower stiffness is in the tangent: with the exact tangent of the
    // corotated energy, Newton converges quadratically, so a large pressure applied at once
    // (the cavity growing by 1 %; embedded in a few coarse elements, it makes the equilibrium
    // unstable at about 100 kPa: the pressure's stiffness there is as large as the elements') takes
    // few iterations to 1e-8 mm, the last ones squaring the correction (c_{k+1} <= C c_k^2).
    const Result r = run(cavityBeam("large/energy", pressure(60)), 1);
    EXPECT_GT(r.space.deltaA[0], 0.008 * icosahedronVolume(3));
    const std::vector<double>& c = r.space.newtonCorrections;
    ASSERT_GE(c.size(), 3u);
    EXPECT_LE(c.size(), 10u);
    std::string history;
    for (double v : c) history += formatValue(v) + " ";
    // The corrections from 0.05 mm down to the round-off floor (1e-11 mm): quadratic, C below
    // 1 mm^-1 here; at a linear rate (a tangent without the pressure's stiffness) c_{k+1} / c_k^2
    // would grow without bound.
    int pairs = 0;
    for (size_t k = 0; k + 1 < c.size(); ++k)
        if (c[k] < 0.05 && c[k + 1] > 1e-11) {
            EXPECT_LT(c[k + 1], 10 * c[k] * c[k]) << history;
            ++pairs;
        }
    EXPECT_GE(pairs, 2) << history;
}

// A dynamic step under a held pressure: the pressure follows the body within the step
// (p dV/dx at x_{k+1}, not at x_k), so Newton's converged step solves backward Euler
//   f_int(x_{k+1}) + p dV/dx(x_{k+1}) - M ((x_{k+1} - x_k)/h - v_k)/h = 0
// (no gravity, no damping), checked by hand from the model, the mass and the cavity's row.
TEST(SurfacePressure, DynamicStepIsBackwardEulerWithTheFollowingPressure) {
    const double p = 20, h = 0.01;
    const std::string xml = cavityBeam("large/energy", pressure(p), false, icosahedron(fem::Vec3(50, 5, 5), 3).triangles,
                                       R"(<EulerImplicitSolver rayleighMass="0" rayleighStiffness="0" newtonIterations="20"/>)");
    const Result first = run(xml, 1), second = run(xml, 2);
    auto scene = Scene::loadText(xml, "cavity.xml");
    const auto& solver = dynamic_cast<const ConstraintSolver&>(*scene->findComponent("Beam/constraints")).getSolver();
    const auto& cavity = dynamic_cast<const Actuator&>(*scene->findComponent("Beam/Cavity/cavity"));
    const fem::SoftBodyModel& model = solver.getModel();
    const Eigen::VectorXd& x0 = model.restPositions;
    const Eigen::VectorXd &x1 = first.x, &x2 = second.x;
    ASSERT_DOUBLE_EQ(second.space.lambda[0], p);
    const Eigen::VectorXd v1 = (x1 - x0) / h;  // backward Euler from rest (the correction too: v += dx / h)
    auto residual = [&](const Eigen::VectorXd& pressureAt) {
        Eigen::VectorXd R;
        model.calcInternalForce(x2, R);
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, x2.size());
        cavity.addRow(pressureAt, H);
        R += p * H.row(0).transpose() - model.lumpedMass.cwiseProduct((x2 - x1) / h - v1) / h;
        model.zeroFixed(R);
        return R.norm();
    };
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, x2.size());
    cavity.addRow(x2, H);
    const double scale = p * H.norm();  // the pressure's nodal load, mN
    EXPECT_LT(residual(x2), 1e-8 * scale);
    // The pressure frozen at x_k would not solve it: the test sees which one the step took.
    EXPECT_GT(residual(x1), 1e3 * residual(x2));
    std::printf("residual with the pressure at x_k+1: %.3g mN, at x_k: %.3g mN (load %.3g mN)\n", residual(x2), residual(x1), scale);
}

TEST(SurfacePressure, LoadTimeErrors) {
    const Surface s = icosahedron(fem::Vec3(50, 5, 5), 3);
    // The triangles with the first one removed: open.
    const std::string open = s.triangles.substr(s.triangles.find("  ") + 2);
    expectSceneErrorAt(cavityBeam("small", pressure(1), false, open), "triangles=",
                       "the cavity's surface is not a closed, consistently oriented surface: 3 open edges used by one triangle only");
    expectSceneErrorAt(cavityBeam("small", pressure(1), false, open), "triangles=", "give allowOpen=\"true\"");
    // The first triangle reversed: inconsistent.
    std::string flippedOne = s.triangles;
    flippedOne.replace(0, 7, "0 5 11 ");
    expectSceneErrorAt(cavityBeam("small", pressure(1), false, flippedOne), "triangles=",
                       "edges two triangles traverse the same way (their orientations disagree)");
    // All reversed: normals into the air.
    std::string reversed;
    {
        std::istringstream in(s.triangles);
        int a, b, c;
        while (in >> a >> b >> c) reversed += std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b) + " ";
    }
    expectSceneErrorAt(cavityBeam("small", pressure(1), false, reversed), "triangles=", "its triangles' normals point into the air");
    EXPECT_NO_THROW(Scene::loadText(cavityBeam("small", pressure(1) + R"( flipNormal="true")", false, reversed), "cavity.xml"));
    expectSceneErrorAt(cavityBeam("small", pressure(1) + R"( flipNormal="true")"), "flipNormal=", "once flipped: remove flipNormal");
    expectSceneErrorAt(cavityBeam("small", pressure(1) + R"( allowOpen="true")"), "allowOpen=", "the surface is closed");
    EXPECT_NO_THROW(Scene::loadText(cavityBeam("small", pressure(1) + R"( allowOpen="true")", false, open), "cavity.xml"));
    expectSceneErrorAt(cavityBeam("small", pressure(1), false, s.triangles + " 1"), "triangles=", "expected 3 point indices per triangle");
    expectSceneErrorAt(cavityBeam("small", pressure(1), false, s.triangles + " 1 2 12"), "triangles=", "point index 12 is out of range");
    expectSceneErrorAt(cavityBeam("small", pressure(1) + R"( minPressure="2" maxPressure="1")"), "maxPressure=", "contradictory limits");
    expectSceneErrorAt(cavityBeam("small", R"(valueType="volume")"), "valueType=", "volumeGrowth");
}
