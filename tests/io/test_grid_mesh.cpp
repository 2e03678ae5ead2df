// GridMesh: counts, volume and orientation of the generated tetrahedra, boundary triangles against
// the faces of the tetrahedra, use as a MeshLoader in a soft-body scene (the same run as a loader
// reading the same box from a file), and the scene errors.
#include "IoTestUtil.h"

#include "io/GridMesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <map>

using namespace soro;
using namespace soro::test;

namespace {

// A scene whose only component is `element` (line 2), e.g. <GridMesh name="grid" .../>.
std::unique_ptr<Scene> gridScene(const std::string& element) { return Scene::loadText(sceneXml(element + "\n"), "grid.xml"); }

const GridMesh& grid(const Scene& scene) { return dynamic_cast<const GridMesh&>(*scene.findComponent("grid")); }

// Signed volume V = (p1-p0).((p2-p0)x(p3-p0)) / 6 (mm^3).
double volume(const std::vector<Vec3>& p, const fem::Tet& t) {
    return (p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])) / 6.0;
}

// A cantilever on `mesh` (a GridMesh or MeshLoader element named "grid"), statics or dynamics.
std::string cantilever(const std::string& mesh, const std::string& solver) {
    return sceneXml("    <Node name=\"Beam\">\n        " + mesh + "\n" + R"(        <MeshTopology name="topology" src="@grid"/>
        <MechanicalObject name="dofs" src="@grid"/>
        <TetrahedronFEMForceField name="ff" method="large" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        )" + solver + R"(
    </Node>
)");
}

Eigen::VectorXd runPositions(const std::string& xml, long samples, const std::string& dir) {
    auto scene = Scene::loadText(xml, "cantilever.xml");
    Simulation simulation(*scene);
    runScene(simulation, samples, freshDirectory(dir));
    return beamBody(*scene).getState(simulation.getState()).x;
}

}  // namespace

TEST(GridMesh, CountsAndCorners) {
    auto scene = gridScene(R"(<GridMesh name="grid" min="-1 2 3" max="5 7 13" n="3 4 5"/>)");
    const GridMesh& g = grid(*scene);
    ASSERT_EQ(g.getPositions().size(), 4u * 5u * 6u);
    EXPECT_EQ(g.getTetrahedra().size(), 6u * 3u * 4u * 5u);
    EXPECT_EQ(g.tetrahedra.get().size(), 4 * g.getTetrahedra().size());
    EXPECT_EQ(g.getTriangles().size(), 2u * 2u * (3u * 4u + 4u * 5u + 5u * 3u));
    EXPECT_EQ(g.triangles.get().size(), 3 * g.getTriangles().size());
    // Node i + (nx+1)(j + (ny+1)k) is min + (i dx, j dy, k dz).
    EXPECT_TRUE(g.getPositions().front().isApprox(Vec3(-1, 2, 3), 1e-15));
    EXPECT_TRUE(g.getPositions().back().isApprox(Vec3(5, 7, 13), 1e-15));
    EXPECT_TRUE(g.getPositions()[1 + 4 * (2 + 5 * 3)].isApprox(Vec3(1, 4.5, 9), 1e-15));
}

TEST(GridMesh, LargerGridNodeCount) {
    auto scene = gridScene(R"(<GridMesh name="grid" max="40 40 200" n="8 8 40"/>)");
    EXPECT_EQ(grid(*scene).getPositions().size(), 9u * 9u * 41u);
    EXPECT_EQ(grid(*scene).getTetrahedra().size(), 6u * 8u * 8u * 40u);
}

TEST(GridMesh, VolumesPositiveAndSumToTheBox) {
    // Also rotated and translated: a rigid motion keeps volumes and orientations.
    for (const std::string transform : {"", R"( rotation="30 -40 75" translation="100 -20 5")"}) {
        SCOPED_TRACE(transform);
        auto scene = gridScene(R"(<GridMesh name="grid" min="-1 2 3" max="5 7 13.5" n="3 4 7")" + transform + "/>");
        const GridMesh& g = grid(*scene);
        const double box = 6.0 * 5.0 * 10.5;
        double total = 0;
        for (size_t e = 0; e < g.getTetrahedra().size(); ++e) {
            const double v = volume(g.getPositions(), g.getTetrahedra()[e]);
            EXPECT_GT(v, 0.0) << "tetrahedron " << e;
            total += v;
        }
        EXPECT_NEAR(total, box, 1e-12 * box);
    }
}

TEST(GridMesh, TrianglesAreTheBoundaryFacesOrientedOutwards) {
    auto scene = gridScene(R"(<GridMesh name="grid" max="3 2 4" n="3 2 4" rotation="10 20 30"/>)");
    const GridMesh& g = grid(*scene);
    const auto& p = g.getPositions();
    // Faces of the tetrahedra, keyed by sorted nodes: count, and the node opposite the face.
    std::map<std::array<int, 3>, std::pair<int, int>> faces;
    for (const auto& t : g.getTetrahedra())
        for (int skip = 0; skip < 4; ++skip) {
            std::array<int, 3> f;
            for (int i = 0, k = 0; i < 4; ++i)
                if (i != skip) f[k++] = t[i];
            std::sort(f.begin(), f.end());
            auto& entry = faces[f];
            ++entry.first;
            entry.second = t[skip];
        }
    size_t boundary = 0;
    for (const auto& [f, entry] : faces) boundary += entry.first == 1;
    EXPECT_EQ(g.getTriangles().size(), boundary);
    for (const auto& tri : g.getTriangles()) {
        std::array<int, 3> key = tri;
        std::sort(key.begin(), key.end());
        auto found = faces.find(key);
        ASSERT_NE(found, faces.end()) << tri[0] << " " << tri[1] << " " << tri[2] << " is not a face of a tetrahedron";
        EXPECT_EQ(found->second.first, 1) << "an inner face";
        // Outwards: the opposite node of its tetrahedron is behind the triangle.
        const Vec3 normal = (p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]);
        EXPECT_LT(normal.dot(p[found->second.second] - p[tri[0]]), 0.0);
    }
}

TEST(GridMesh, RunsLikeAMeshLoaderOfTheSameBox) {
    // The same 40 x 10 x 10 mm box, 8 x 2 x 2 cells, read from a file (exact coordinates).
    auto dir = freshDirectory("grid-mesh-file");
    auto file = dir / "box.vtk";
    writeBoxVtk(file.string(), fem::Vec3(40, 10, 10), 8, 2, 2);
    const std::string gridElement = R"(<GridMesh name="grid" max="40 10 10" n="8 2 2"/>)";
    const std::string loaderElement = "<MeshLoader name=\"grid\" filename=\"" + file.string() + "\"/>";
    for (const std::string solver : {"<StaticSolver/>", "<EulerImplicitSolver rayleighStiffness=\"0.1\" rayleighMass=\"0.1\"/>"}) {
        SCOPED_TRACE(solver);
        Eigen::VectorXd fromGrid = runPositions(cantilever(gridElement, solver), 3, "grid-mesh-run");
        Eigen::VectorXd fromFile = runPositions(cantilever(loaderElement, solver), 3, "grid-mesh-run-file");
        ASSERT_TRUE(fromGrid.allFinite());
        EXPECT_EQ(fromGrid, fromFile);
        // Gravity bends it: the free end (x = 40) goes down.
        EXPECT_LT(fromGrid(3 * 8 + 2), -1e-3);
    }
}

TEST(GridMesh, DataLinksToPositionsAndTetrahedra) {
    std::string xml = sceneXml(R"(    <Node name="Beam">
        <GridMesh name="grid" max="40 10 10" n="4 1 1"/>
        <MeshTopology name="topology" position="@grid.position" tetrahedra="@grid.tetrahedra" triangles="@grid.triangles"/>
        <MechanicalObject name="dofs" position="@grid.position"/>
        <TetrahedronFEMForceField method="large" youngModulus="150" poissonRatio="0.45"/>
        <UniformMass totalMass="0.01"/>
        <BoxROI name="clamp" box="-1 -1 -1 0.001 11 11"/>
        <FixedConstraint indices="@clamp.indices"/>
        <StaticSolver/>
    </Node>
)");
    auto scene = Scene::loadText(xml, "links.xml");
    const auto& topology = dynamic_cast<const MeshSource&>(*scene->findComponent("Beam/topology"));
    EXPECT_EQ(topology.getTetrahedra().size(), 24u);
    EXPECT_EQ(topology.getTriangles().size(), 2u * 2u * (4u + 1u + 4u));
    Simulation simulation(*scene);
    runScene(simulation, 2, freshDirectory("grid-mesh-links"));
    EXPECT_TRUE(beamBody(*scene).getState(simulation.getState()).x.allFinite());
}

TEST(GridMesh, MinNotBelowMax) {
    std::string element = R"(<GridMesh name="grid" min="0 10 0" max="40 10 10" n="4 1 1"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "max="),
                     "GridMesh 'grid': attribute 'max': expected max > min on every axis, got y: max 10 <= min 10 mm");
    element = R"(<GridMesh name="grid" max="40 10 -1" n="4 1 1"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "max="),
                     "GridMesh 'grid': attribute 'max': expected max > min on every axis, got z: max -1 <= min 0 mm");
}

TEST(GridMesh, CellCounts) {
    std::string element = R"(<GridMesh name="grid" max="40 10 10" n="4 0 1"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "n="), "GridMesh 'grid': attribute 'n': expected a value >= 1, got 0");
    element = R"(<GridMesh name="grid" max="40 10 10" n="4 1"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "n="), "GridMesh 'grid': attribute 'n': expected 3 values, got 2");
    element = R"(<GridMesh name="grid" max="40 10 10" n="4 -1 1"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "n="), "GridMesh 'grid': attribute 'n': expected indices >= 0, got -1");
    element = R"(<GridMesh name="grid" max="40 10 10"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "<GridMesh"), "GridMesh 'grid': missing required attribute 'n'");
}

TEST(GridMesh, TooLarge) {
    // 6 * 100 * 100 * 84 = 5.04M tetrahedra, refused before anything is allocated.
    std::string element = R"(<GridMesh name="grid" max="1 1 1" n="100 100 84"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "n="),
                     "GridMesh 'grid': attribute 'n': the grid would have 5040000 tetrahedra (6 per cell), more than the limit of 5000000");
    // Products beyond 32 bits do not overflow.
    element = R"(<GridMesh name="grid" max="1 1 1" n="100000 100000 100000"/>)";
    expectSceneError(sceneXml(element + "\n"), 2, col(element, "n="), "the grid would have 6000000000000000 tetrahedra");
}
