// PartialFixedConstraint: a cube on three symmetry planes (u_x = 0 on x = 0, u_y = 0 on y = 0,
// u_z = 0 on z = 0) under a uniform traction on x = L, against the uniaxial solution of linear
// elasticity (reference: Hooke's law, sigma_xx = sigma the only stress): u_x = sigma x / E,
// u_y = -nu sigma y / E, u_z = -nu sigma z / E. That field is linear, so linear tetrahedra
// ("small") with consistent nodal loads reproduce it to round-off.
#include "../core/SceneTestUtil.h"

#include "io/GridMesh.h"
#include "softbody/MechanicalObject.h"
#include "solver/Simulation.h"
#include "solver/SoftBodySolver.h"

#include <Eigen/Geometry>

#include <map>

using namespace soro;
using namespace soro::test;

namespace {

constexpr double kL = 10.0;       // mm
constexpr double kE = 1000.0;     // kPa
constexpr double kNu = 0.3;
constexpr double kSigma = -20.0;  // kPa (compression)

const char* kGrid = R"(<GridMesh name="grid" max="10 10 10" n="3 3 3"/>)";

std::string cubeScene(const std::string& load) {
    return sceneXml(R"(    <Node name="Cube" gravity="0 0 0">
        )" + std::string(kGrid) + R"(
        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <TetrahedronFEMForceField method="small" youngModulus="1000" poissonRatio="0.3"/>
        <BoxROI name="x0" box="-1 -1 -1 0.001 11 11"/>
        <PartialFixedConstraint indices="@x0.indices" fixedDirections="1 0 0"/>
        <BoxROI name="y0" box="-1 -1 -1 11 0.001 11"/>
        <PartialFixedConstraint indices="@y0.indices" fixedDirections="0 1 0"/>
        <BoxROI name="z0" box="-1 -1 -1 11 11 0.001"/>
        <PartialFixedConstraint indices="@z0.indices" fixedDirections="0 0 1"/>
        )" + load + R"(
        <StaticSolver name="solver"/>
    </Node>
)");
}

}  // namespace

TEST(PartialFixedConstraint, SymmetryPlanesGiveTheUniaxialSolution) {
    // The consistent nodal loads of the traction sigma on the face x = L: sigma A / 3 in x per
    // triangle corner, from the grid's boundary triangles.
    auto gridScene = Scene::loadText(sceneXml("    " + std::string(kGrid) + "\n"), "grid.xml");
    const auto& grid = dynamic_cast<const GridMesh&>(*gridScene->findComponent("grid"));
    const std::vector<Vec3>& p = grid.getPositions();
    std::map<int, double> loads;
    for (const auto& tri : grid.getTriangles()) {
        if (p[tri[0]].x() != kL || p[tri[1]].x() != kL || p[tri[2]].x() != kL) continue;
        const double area = 0.5 * (p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]).norm();
        for (int a : tri) loads[a] += kSigma * area / 3;
    }
    ASSERT_EQ(loads.size(), 16u);  // the 4 x 4 nodes of the face
    std::string indices, forces;
    double total = 0;
    for (const auto& [node, fx] : loads) {
        indices += std::to_string(node) + " ";
        forces += formatValue(fx) + " 0 0  ";
        total += fx;
    }
    EXPECT_NEAR(total, kSigma * kL * kL, 1e-12 * kL * kL * -kSigma);

    auto scene = Scene::loadText(cubeScene("<ConstantForceField indices=\"" + indices + "\" forces=\"" + forces + "\"/>"), "cube.xml");
    // The fixed DOFs: exactly the flagged axes of the nodes on each plane.
    std::vector<int> expectedFixed;
    for (int i = 0; i < static_cast<int>(p.size()); ++i)
        for (int axis = 0; axis < 3; ++axis)
            if (p[i][axis] == 0.0) expectedFixed.push_back(3 * i + axis);
    const fem::SoftBodyModel& model = dynamic_cast<const SoftBodySolver&>(*scene->findComponent("Cube/solver")).getModel();
    EXPECT_EQ(model.fixedDofs, expectedFixed);

    Simulation simulation(*scene);
    RunOptions options;
    options.samples = 1;
    options.outputDirectory = freshDirectory("partial-fixed").string();
    simulation.run(options);
    const auto& body = dynamic_cast<const MechanicalObject&>(*scene->findComponent("Cube/dofs"));
    const Eigen::VectorXd u = body.getState(simulation.getState()).x - body.getRestPositions();
    const double scale = -kSigma * kL / kE;  // 0.2 mm
    for (int i = 0; i < static_cast<int>(p.size()); ++i) {
        const Vec3 expected(kSigma * p[i].x() / kE, -kNu * kSigma * p[i].y() / kE, -kNu * kSigma * p[i].z() / kE);
        EXPECT_LT((u.segment<3>(3 * i) - expected).cwiseAbs().maxCoeff(), 1e-12 * scale) << "node " << i;
    }
    // The end face moved by sigma L / E, the width grew by nu |sigma| L / E.
    EXPECT_NEAR(u.maxCoeff(), -kNu * kSigma * kL / kE, 1e-12 * scale);
    EXPECT_NEAR(u.minCoeff(), kSigma * kL / kE, 1e-12 * scale);
}

TEST(PartialFixedConstraint, FixAllHoldsTheFlaggedAxisOfEveryNode) {
    auto scene = Scene::loadText(sceneXml(R"(    <Node name="Plate" gravity="0 0 0">
        <GridMesh name="grid" max="10 10 1" n="2 2 1"/>
        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <TetrahedronFEMForceField method="small" youngModulus="1000" poissonRatio="0.3"/>
        <PartialFixedConstraint fixAll="true" fixedDirections="0 0 1"/>
        <BoxROI name="x0" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@x0.indices"/>
        <StaticSolver name="solver"/>
    </Node>
)"),
                                 "plate.xml");
    const fem::SoftBodyModel& model = dynamic_cast<const SoftBodySolver&>(*scene->findComponent("Plate/solver")).getModel();
    const auto& body = dynamic_cast<const MechanicalObject&>(*scene->findComponent("Plate/dofs"));
    std::vector<int> expected;
    for (int i = 0; i < body.getNodeCount(); ++i)
        for (int axis = 0; axis < 3; ++axis)
            if (axis == 2 || body.rest_position.get()[i].x() == 0.0) expected.push_back(3 * i + axis);
    EXPECT_EQ(model.fixedDofs, expected);
}
