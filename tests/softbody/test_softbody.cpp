// Soft bodies in scenes: loading, solving against a second method, state copy and reset.
#include "../core/SceneTestUtil.h"
#include "SoftTestUtil.h"

#include "fem/CholmodSolver.h"
#include <Eigen/Dense>
#include "fem/CorotationalTetrahedronFEM.h"
#include "fem/LinearTetrahedronFEM.h"
#include "softbody/TetrahedronFEMForceField.h"
#include "softbody/BoundaryConditions.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"

using namespace soro;
using namespace soro::test;

namespace {

// A 100 x 10 x 10 mm cantilever clamped at x = 0 with a tip load, in the given method.
std::string cantileverScene(const std::string& mesh, const std::string& forceField, const std::string& solver) {
    return R"(<Node name="root" gravity="0 0 0" dt="0.01">
    <Node name="Beam">
        <MeshLoader name="loader" filename=")" + mesh + R"("/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        )" + forceField + R"(
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        <BoxROI name="tip" box="99.999 -1 -1 101 11 11"/>
        <ConstantForceField indices="@tip.indices" totalForce="0 0 -1"/>
        )" + solver + R"(
    </Node>
</Node>)";
}

std::filesystem::path beamMesh(int nx, int ny, int nz) {
    auto dir = freshDirectory("beam-mesh-" + std::to_string(nx));
    auto path = dir / "beam.vtk";
    writeBoxVtk(path.string(), fem::Vec3(100, 10, 10), nx, ny, nz);
    return path;
}

Eigen::VectorXd runAndGetPositions(Scene& scene, long samples) {
    Simulation simulation(scene);
    RunOptions options;
    options.samples = samples;
    options.outputDirectory = freshDirectory("soft-run").string();
    simulation.run(options);
    auto* body = dynamic_cast<MechanicalObject*>(scene.findComponent("Beam/dofs"));
    return body->getState(simulation.getState()).x;
}

}  // namespace

TEST(SoftBody, LinearStaticCantileverMatchesADirectSolve) {
    auto mesh = beamMesh(10, 2, 2);
    auto scene = Scene::loadText(cantileverScene(mesh.string(),
                                                 R"(<TetrahedronFEMForceField method="small" youngModulus="150" poissonRatio="0.45"/>)",
                                                 "<StaticSolver/>"),
                                 "cantilever.xml");
    Eigen::VectorXd x = runAndGetPositions(*scene, 1);

    // Second method: assemble K0 directly and solve K0 u = f with an Eigen dense LDLT.
    fem::TetMesh box = fem::makeBoxMesh(fem::Vec3(100, 10, 10), 10, 2, 2);
    fem::LinearTetrahedronFEM linear(box.points, box.tetrahedra, 150.0, 0.45);
    const int n = static_cast<int>(box.points.size());
    struct Dense : fem::ElementMatrixSink {
        Eigen::MatrixXd K;
        void addElementMatrix(const fem::Tet& t, const fem::Mat12& Ke) override {
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b) K.block<3, 3>(3 * t[a], 3 * t[b]) += Ke.block<3, 3>(3 * a, 3 * b);
        }
    } dense;
    dense.K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    Eigen::VectorXd rest(3 * n), f = Eigen::VectorXd::Zero(3 * n);
    for (int i = 0; i < n; ++i) rest.segment<3>(3 * i) = box.points[i];
    linear.addStiffness(rest, dense);
    std::vector<int> freeDofs;
    int tipNodes = 0;
    for (int i = 0; i < n; ++i) tipNodes += box.points[i].x() > 99.999;
    for (int i = 0; i < n; ++i) {
        if (box.points[i].x() > 99.999) f[3 * i + 2] = -1.0 / tipNodes;
        if (box.points[i].x() > 0.001)
            for (int a = 0; a < 3; ++a) freeDofs.push_back(3 * i + a);
    }
    Eigen::MatrixXd Kff(freeDofs.size(), freeDofs.size());
    Eigen::VectorXd ff(freeDofs.size());
    for (size_t r = 0; r < freeDofs.size(); ++r) {
        ff[r] = f[freeDofs[r]];
        for (size_t c = 0; c < freeDofs.size(); ++c) Kff(r, c) = dense.K(freeDofs[r], freeDofs[c]);
    }
    Eigen::VectorXd uf = Kff.ldlt().solve(ff);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * n);
    for (size_t r = 0; r < freeDofs.size(); ++r) u[freeDofs[r]] = uf[r];
    Eigen::VectorXd displacement = x - rest;
    EXPECT_GT(u.cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_LT((displacement - u).cwiseAbs().maxCoeff(), 1e-9 * u.cwiseAbs().maxCoeff());
}

TEST(SoftBody, TetrahedronFEMFormulationSelectsTheCorotationalModel) {
    // formulation: default sofa (SOFA's force, no potential for large), energy on request
    using Co = fem::CorotationalTetrahedronFEM;
    auto mesh = beamMesh(2, 1, 1);
    const std::pair<std::string, std::pair<Co::Formulation, bool>> cases[] = {
        {R"(method="large")", {Co::Formulation::Sofa, false}},
        {R"(method="polar")", {Co::Formulation::Sofa, true}},
        {R"(method="large" formulation="energy")", {Co::Formulation::Energy, true}},
        {R"(method="polar" formulation="energy")", {Co::Formulation::Energy, true}},
    };
    for (const auto& [attributes, expected] : cases) {
        SCOPED_TRACE(attributes);
        auto scene = Scene::loadText(cantileverScene(mesh.string(),
                                                     "<TetrahedronFEMForceField name=\"fem\" " + attributes +
                                                         R"( youngModulus="150" poissonRatio="0.45"/>)",
                                                     "<EulerImplicitSolver/>"),
                                     "formulation.xml");
        auto* fem = dynamic_cast<TetrahedronFEMForceField*>(scene->findComponent("Beam/fem"));
        ASSERT_NE(fem, nullptr);
        auto* co = dynamic_cast<const Co*>(&fem->getForceField());
        ASSERT_NE(co, nullptr);
        EXPECT_EQ(co->getFormulation(), expected.first);
        EXPECT_EQ(co->hasPotential(), expected.second);
    }
}

TEST(SoftBody, CopiedStateRestoresTheSoftBody) {
    auto mesh = beamMesh(6, 1, 1);
    auto scene = Scene::loadText(cantileverScene(mesh.string(),
                                                 R"(<TetrahedronFEMForceField method="large" youngModulus="150" poissonRatio="0.45"/>)",
                                                 R"(<EulerImplicitSolver rayleighStiffness="0.01"/>)"),
                                 "dynamic.xml");
    auto* body = dynamic_cast<MechanicalObject*>(scene->findComponent("Beam/dofs"));
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 5;
    options.outputDirectory = freshDirectory("soft-copy").string();
    simulation.run(options);
    SimTK::State saved = simulation.getState();
    simulation.run(options);
    Eigen::VectorXd x1 = body->getState(simulation.getState()).x, v1 = body->getState(simulation.getState()).v;
    simulation.setState(saved);
    simulation.run(options);
    EXPECT_TRUE(body->getState(simulation.getState()).x == x1);
    EXPECT_TRUE(body->getState(simulation.getState()).v == v1);
    EXPECT_GT((x1 - body->getRestPositions()).norm(), 1e-3);
    // Reset: back to the rest shape.
    simulation.reset();
    EXPECT_TRUE(body->getState(simulation.getState()).x == body->getRestPositions());
}

TEST(SoftBody, DiamondMeshLoadsWithTheSoftRobotsTransform) {
    // Reference facts (../shared/data/softrobots-diamond/README.md): 1628 nodes, 4147 tetrahedra;
    // rotated 90 degrees about x then moved +35 mm in z, 58 nodes in the fixed box; the effector
    // point (0, 0, 125) lies inside the top of the mesh.
    const std::string mesh = std::string(SORO_SHARED_DIR) + "/data/softrobots-diamond/diamond.vtk";
    if (!std::filesystem::exists(mesh)) GTEST_SKIP() << "Diamond mesh not present: " << mesh;
    auto scene = Scene::loadText(R"(<Node name="root" gravity="0 0 -9810" dt="0.01">
    <Node name="Diamond">
        <MeshVTKLoader name="loader" filename=")" + mesh + R"(" rotation="90 0 0" translation="0 0 35"/>
        <MeshTopology name="topology" src="@loader"/>
        <MechanicalObject name="dofs" src="@loader"/>
        <UniformMass totalMass="0.5"/>
        <TetrahedronFEMForceField method="large" youngModulus="180" poissonRatio="0.45"/>
        <BoxROI name="base" box="-15 -15 -40 15 15 10"/>
        <FixedConstraint indices="@base.indices"/>
        <StaticSolver/>
    </Node>
</Node>)",
                                 "diamond.xml");
    auto* body = dynamic_cast<MechanicalObject*>(scene->findComponent("Diamond/dofs"));
    ASSERT_NE(body, nullptr);
    EXPECT_EQ(body->getNodeCount(), 1628);
    auto* box = dynamic_cast<BoxROI*>(scene->findComponent("Diamond/base"));
    EXPECT_EQ(box->indices.get().size(), 58u);
    double top = -1e9;
    for (const auto& p : body->rest_position.get()) top = std::max(top, p.z());
    EXPECT_GT(top, 125.0);
    // Under its own weight the robot sags (downwards) by a finite amount.
    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 1;
    options.outputDirectory = freshDirectory("diamond").string();
    simulation.run(options);
    Eigen::VectorXd u = body->getState(simulation.getState()).x - body->getRestPositions();
    double sag = 0;
    for (int i = 0; i < body->getNodeCount(); ++i) sag = std::min(sag, u[3 * i + 2]);
    EXPECT_LT(sag, -0.01);
    EXPECT_GT(sag, -50.0);
}

TEST(SoftBody, RigidAndSoftBodiesRunTogether) {
    // A pendulum and a dynamic beam in one scene, stepped at the same sampling period: each
    // behaves as it does alone.
    auto mesh = beamMesh(6, 1, 1);
    std::string soft = cantileverScene(mesh.string(),
                                       R"(<TetrahedronFEMForceField method="small" youngModulus="150" poissonRatio="0.45"/>)",
                                       R"(<EulerImplicitSolver/>)");
    std::string pendulum = R"(
    <Node name="Pendulum">
        <RigidBody name="bob" mass="1" position="0 0 -500"/>
        <PinJoint name="hinge" child="@bob" location="0 0 500" axis="0 1 0" angle="5"/>
    </Node>
    <WriteState filename="rigid.csv"/>
</Node>)";
    std::string both = soft.substr(0, soft.rfind("</Node>")) + pendulum;
    auto scene = Scene::loadText(both, "both.xml");
    auto alone = Scene::loadText(soft, "soft.xml");
    Eigen::VectorXd x1 = runAndGetPositions(*scene, 10), x2 = runAndGetPositions(*alone, 10);
    EXPECT_TRUE(x1 == x2);
    EXPECT_GT((x1 - dynamic_cast<MechanicalObject*>(alone->findComponent("Beam/dofs"))->getRestPositions()).norm(), 1e-6);
}
